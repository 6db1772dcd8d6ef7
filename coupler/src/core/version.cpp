// Version of the coupler library.
namespace cfddem {
const char *coupler_version() { return "0.1.0"; }
}    // namespace cfddem
