#include "cfddem/grid.h"

#include <cstring>

namespace cfddem {

namespace {
const char *const kFaceNames[kNumFaces] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
}

const char *face_name(Face f) { return kFaceNames[static_cast<int>(f)]; }

Face face_from_name(const char *name)
{
  for (int f = 0; f < kNumFaces; ++f)
    if (std::strcmp(name, kFaceNames[f]) == 0) return static_cast<Face>(f);
  throw ConfigError(std::string("unknown face '") + name + "' (use xlo, xhi, ylo, yhi, zlo or zhi)");
}

}    // namespace cfddem
