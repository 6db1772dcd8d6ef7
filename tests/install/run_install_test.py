#!/usr/bin/python3
"""ctest driver: install the build into a temporary prefix and use it as another project would.

    run_install_test.py MODE --cmake CMAKE --build-dir B --source-dir S --libdir LIB
                        --pythondir PY [--cc CC] [--cxx CXX]

Every mode installs with `cmake --install B --prefix T/stage` (T a new temporary folder),
moves the tree to T/prefix, so that installed files can refer to each other only by relative
paths, and runs the installed programs with an environment that names nothing of the source
or build tree (no LD_LIBRARY_PATH, PYTHONPATH, CMAKE_PREFIX_PATH, PKG_CONFIG_PATH of its own):

  layout  the files are there; libcfddem_lammps.so exports cfddem_register and
          lammpsplugin_init; run paths are $ORIGIN-relative and the cfddem libraries resolve
          inside the prefix; no installed file names the build tree, no installed text the
          source tree; lmp_cfddem and cfddem-scenes, found on PATH, run an installed scene
  cmake   tests/install/consumer, copied out of the source tree, configured with
          CMAKE_PREFIX_PATH = the prefix only, builds and runs the examples the prefix ships
          (the coupler's bed pressure drop against its closed form, the C library example
          through cfddem::lammps and lammps_open) and a check that the library reports the
          version find_package found; the bed example once more, with pkg-config's flags
  python  consumer/use_cfddem.py with PYTHONPATH into the prefix only

Each mode then deletes an installed library and checks that the programs that ran fail
without it: they used the prefix's copy, not one in the build tree.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
PYTHON = "/usr/bin/python3"
ISOLATING = ("LD_LIBRARY_PATH", "PYTHONPATH", "PYTHONHOME", "CMAKE_PREFIX_PATH",
             "PKG_CONFIG_PATH", "CMAKE_INCLUDE_PATH", "CMAKE_LIBRARY_PATH", "CPATH",
             "LIBRARY_PATH", "LAMMPS_POTENTIALS")


class Failure(Exception):
    pass


def run(cmd, env, cwd=None, expect_ok=True, quiet=False):
    """Run cmd; return (status, output). Raise Failure on an unexpected status."""
    proc = subprocess.run(cmd, env=env, cwd=cwd, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True)
    if not quiet or (proc.returncode == 0) != expect_ok:
        print(f"$ {' '.join(cmd)}" + (f"   (in {cwd})" if cwd else ""))
        print(proc.stdout.rstrip())
    if expect_ok and proc.returncode != 0:
        raise Failure(f"{cmd[0]} exited with status {proc.returncode}")
    if not expect_ok and proc.returncode == 0:
        raise Failure(f"{' '.join(cmd)} succeeded but should have failed")
    return proc.returncode, proc.stdout


def check(ok, what):
    print(f"install test: {'ok' if ok else 'FAILED'}: {what}")
    if not ok:
        raise Failure(what)


def install(args, tmp):
    """Install into tmp/stage, move to tmp/prefix; return the prefix."""
    stage, prefix = os.path.join(tmp, "stage"), os.path.join(tmp, "prefix")
    run([args.cmake, "--install", args.build_dir, "--prefix", stage], os.environ, quiet=True)
    os.rename(stage, prefix)
    return prefix


def clean_env(args, prefix, **extra):
    """The environment of a consumer: PATH of the system plus prefix/bin, nothing of ours."""
    env = {k: v for k, v in os.environ.items() if k not in ISOLATING}
    ours = (os.path.realpath(args.build_dir), os.path.realpath(args.source_dir))
    path = [p for p in env.get("PATH", "/usr/bin:/bin").split(os.pathsep)
            if p and not os.path.realpath(p).startswith(ours)]
    env["PATH"] = os.pathsep.join([os.path.join(prefix, "bin")] + path)
    env.update(extra)
    return env


def cfddem_libs(prefix, libdir):
    lib = os.path.join(prefix, libdir)
    return [os.path.join(lib, f) for f in sorted(os.listdir(lib))
            if f.startswith("libcfddem_coupler.so")]


def resolved_libs(binary, env):
    """{soname: path} of the cfddem libraries ldd resolves for binary."""
    _, out = run(["ldd", binary], env, quiet=True)
    libs = {}
    for line in out.splitlines():
        m = re.match(r"\s*(libcfddem\S*)\s+=>\s+(\S+)", line)
        if m:
            libs[m.group(1)] = m.group(2)
    return libs


def is_elf(path):
    with open(path, "rb") as f:
        return f.read(4) == b"\x7fELF"


# ---- layout ---------------------------------------------------------------------------------
def mode_layout(args, tmp):
    prefix = install(args, tmp)
    lib = args.libdir
    expected = ["bin/lmp_cfddem", "bin/cfddem-scenes",
                f"{lib}/libcfddem_lammps.so", f"{lib}/libcfddem_coupler.so",
                "include/cfddem/coupler.h", "include/cfddem/drag.h", "include/cfddem_lammps.h",
                f"{lib}/cmake/cfddem/cfddemConfig.cmake",
                f"{lib}/cmake/cfddem/cfddemConfigVersion.cmake",
                f"{lib}/cmake/cfddem/cfddemTargets.cmake",
                f"{lib}/pkgconfig/cfddem-coupler.pc",
                f"{args.pythondir}/cfddem/__init__.py", f"{args.pythondir}/cfddem/scene_log.py",
                "share/cfddem/inputs/demo/in.demo", "share/cfddem/inputs/packing/in.bonded_sample",
                "share/cfddem/doc/pair_gran_jkr_bond.md", "share/cfddem/doc/coupler.md",
                "share/cfddem/examples/lammps/library_example.c",
                "share/cfddem/examples/coupler/bed_pressure_drop.cpp"]
    missing = [f for f in expected if not os.path.exists(os.path.join(prefix, f))]
    check(not missing, f"installed files present (missing: {', '.join(missing) or 'none'})")
    check(not [f for f in os.listdir(os.path.join(prefix, lib)) if f.endswith(".a")],
          "no static library installed")

    env = clean_env(args, prefix)
    _, out = run(["nm", "-D", "--defined-only", os.path.join(prefix, lib, "libcfddem_lammps.so")],
                 env, quiet=True)
    exported = {line.split()[-1] for line in out.splitlines() if line.strip()}
    check({"cfddem_register", "lammpsplugin_init"} <= exported,
          "libcfddem_lammps.so exports cfddem_register and lammpsplugin_init")

    for binary in ["bin/lmp_cfddem", f"{lib}/libcfddem_lammps.so"]:
        _, out = run(["readelf", "-d", os.path.join(prefix, binary)], env, quiet=True)
        paths = re.findall(r"\((?:RUNPATH|RPATH)\).*\[(.*)\]", out)
        entries = [p for group in paths for p in group.split(":")]
        check(entries and all(p.startswith("$ORIGIN") for p in entries),
              f"{binary}: run path {':'.join(entries) or 'none'} is $ORIGIN-relative")
    lmp = os.path.join(prefix, "bin", "lmp_cfddem")
    libs = resolved_libs(lmp, env)
    real_prefix = os.path.realpath(prefix) + os.sep
    check(set(libs) >= {"libcfddem_lammps.so"} and
          any(k.startswith("libcfddem_coupler.so") for k in libs) and
          all(os.path.realpath(p).startswith(real_prefix) for p in libs.values()),
          f"lmp_cfddem resolves the cfddem libraries inside the prefix: {libs}")

    build = os.path.realpath(args.build_dir).encode()
    source = os.path.realpath(args.source_dir).encode()
    offenders = []
    for root, _, files in os.walk(prefix):
        for name in files:
            path = os.path.join(root, name)
            if os.path.islink(path):
                continue
            with open(path, "rb") as f:
                data = f.read()
            # Binaries keep source file names in LAMMPS's error locations (__FILE__).
            if build in data or (not is_elf(path) and source in data):
                offenders.append(os.path.relpath(path, prefix))
    check(not offenders, "no installed file names the build tree, no text file the source "
          f"tree (offenders: {', '.join(offenders) or 'none'})")

    # lmp_cfddem and cfddem-scenes from PATH, in a folder outside both trees.
    work = os.path.join(tmp, "run")
    os.mkdir(work)
    _, out = run(["lmp_cfddem", "-h"], env, cwd=work, quiet=True)
    check(re.search(r"pair +gran/jkr/bond", out) is not None, "lmp_cfddem -h from PATH lists our styles")
    scenes = os.path.join(os.path.realpath(prefix), "share", "cfddem", "inputs")
    _, out = run(["cfddem-scenes"], env, cwd=work)
    check(out.strip() == scenes, "cfddem-scenes prints the installed scenes folder")
    links = os.path.join(tmp, "links")
    os.mkdir(links)
    os.symlink(os.path.join(prefix, "bin", "cfddem-scenes"), os.path.join(links, "cfddem-scenes"))
    _, out = run([os.path.join(links, "cfddem-scenes"), "packing"], env, cwd=work)
    packing = out.strip()
    check(packing == os.path.join(scenes, "packing"), "cfddem-scenes packing, called through a link")
    _, out = run(["cfddem-scenes", "nosuch"], env, cwd=work, expect_ok=False)
    check("no scene group 'nosuch'" in out and "packing" in out,
          "cfddem-scenes names the groups when asked for a missing one")
    run(["lmp_cfddem", "-in", os.path.join(packing, "in.bonded_sample"), "-var", "inputdir",
         packing, "-log", "log.lammps", "-screen", "none"], env, cwd=work)
    sys.path.insert(0, args.source_dir)  # the source tree's `tools` package reads the log
    from tools.analysis.scene_log import SceneLog
    log = SceneLog(os.path.join(work, "log.lammps"))
    intact = log.column("c_bonds[1]")
    check(os.path.exists(os.path.join(work, "bonded.restart")) and intact[-1] > 0,
          f"the installed scene packing/in.bonded_sample ran: {intact[-1]:g} bonds, a restart")

    # Without the installed coupler library lmp_cfddem must not start (no fallback).
    for path in cfddem_libs(prefix, lib):
        os.remove(path)
    _, out = run(["lmp_cfddem", "-h"], env, cwd=work, expect_ok=False, quiet=True)
    check("libcfddem_coupler" in out, "lmp_cfddem fails without the prefix's libcfddem_coupler.so")


# ---- cmake ----------------------------------------------------------------------------------
def mode_cmake(args, tmp):
    prefix = install(args, tmp)
    env = clean_env(args, prefix)
    src, build = os.path.join(tmp, "consumer"), os.path.join(tmp, "consumer-build")
    shutil.copytree(os.path.join(HERE, "consumer"), src)
    configure = [args.cmake, "-S", src, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                 f"-DCMAKE_PREFIX_PATH={prefix}",
                 "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF",
                 "-DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF"]
    if args.cc:
        configure.append(f"-DCMAKE_C_COMPILER={args.cc}")
    if args.cxx:
        configure.append(f"-DCMAKE_CXX_COMPILER={args.cxx}")
    run(configure, env, quiet=True)
    with open(os.path.join(build, "CMakeCache.txt")) as f:
        cache = f.read()
    found = re.search(r"^cfddem_DIR:PATH=(.*)$", cache, re.M)
    check(found is not None and os.path.realpath(found.group(1)).startswith(os.path.realpath(prefix)),
          f"find_package(cfddem) used the prefix: {found.group(1) if found else 'not found'}")
    run([args.cmake, "--build", build, "-j2"], env, quiet=True)
    bed, pair = os.path.join(build, "bed_pressure_drop"), os.path.join(build, "library_example")
    vcheck = os.path.join(build, "version_check")
    real_prefix = os.path.realpath(prefix) + os.sep
    for exe in (bed, pair, vcheck):
        libs = resolved_libs(exe, env)
        check(libs and all(os.path.realpath(p).startswith(real_prefix) for p in libs.values()),
              f"{os.path.basename(exe)} resolves the cfddem libraries inside the prefix: {libs}")
    run([bed], env, cwd=tmp)
    run([pair], env, cwd=tmp)
    run([vcheck], env, cwd=tmp)

    # pkg-config: the coupler program compiled by hand against cfddem-coupler.pc.
    pc_env = dict(env, PKG_CONFIG_PATH=os.path.join(prefix, args.libdir, "pkgconfig"))
    _, flags = run(["pkg-config", "--cflags", "--libs", "cfddem-coupler"], pc_env)
    _, version = run(["pkg-config", "--modversion", "cfddem-coupler"], pc_env, quiet=True)
    check(os.path.join(os.path.realpath(prefix), "include") in
          [os.path.realpath(f[2:]) for f in flags.split() if f.startswith("-I")],
          "pkg-config's include folder is the prefix's")
    bed_pc = os.path.join(tmp, "bed_pressure_drop_pc")
    run([args.cxx or "c++", "-O2",
         os.path.join(prefix, "share", "cfddem", "examples", "coupler", "bed_pressure_drop.cpp"),
         "-o", bed_pc] + flags.split(), pc_env)
    lib_env = dict(env, LD_LIBRARY_PATH=os.path.join(prefix, args.libdir))
    run([bed_pc], lib_env, cwd=tmp)
    print(f"install test: cfddem-coupler.pc version {version.strip()}")

    for path in cfddem_libs(prefix, args.libdir):
        os.remove(path)
    for exe in (bed, pair, vcheck):
        _, out = run([exe], env, cwd=tmp, expect_ok=False, quiet=True)
        check("libcfddem_coupler" in out,
              f"{os.path.basename(exe)} fails without the prefix's libcfddem_coupler.so")


# ---- python ---------------------------------------------------------------------------------
def mode_python(args, tmp):
    prefix = install(args, tmp)
    site = os.path.join(prefix, args.pythondir)
    env = clean_env(args, prefix, PYTHONPATH=site)
    work = os.path.join(tmp, "run")
    os.mkdir(work)
    script = os.path.join(work, "use_cfddem.py")
    shutil.copy(os.path.join(HERE, "consumer", "use_cfddem.py"), script)
    # -s: no user site folder; the script's own folder holds nothing of cfddem.
    run([PYTHON, "-s", script, prefix], env, cwd=work)

    os.remove(os.path.join(prefix, args.libdir, "libcfddem_lammps.so"))
    _, out = run([PYTHON, "-s", script, prefix], env, cwd=work, expect_ok=False, quiet=True)
    check("libcfddem_lammps.so is missing" in out,
          "use_cfddem.py fails without the prefix's libcfddem_lammps.so")


MODES = {"layout": mode_layout, "cmake": mode_cmake, "python": mode_python}
ARGS = None


class InstalledTree(unittest.TestCase):
    """One test per mode; ctest runs each mode as its own entry."""

    def run_mode(self, mode):
        tmp = tempfile.mkdtemp(prefix=f"cfddem-install-{mode}-")
        try:
            MODES[mode](ARGS, tmp)
        except Failure as e:
            self.fail(f"install test {mode}: {e} (files kept in {tmp})")
        shutil.rmtree(tmp)

    def test_layout(self):
        self.run_mode("layout")

    def test_cmake(self):
        self.run_mode("cmake")

    def test_python(self):
        self.run_mode("python")


def main():
    global ARGS
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("mode", choices=sorted(MODES))
    parser.add_argument("--cmake", required=True)
    parser.add_argument("--build-dir", required=True)
    parser.add_argument("--source-dir", required=True)
    parser.add_argument("--libdir", required=True, help="CMAKE_INSTALL_LIBDIR of the build")
    parser.add_argument("--pythondir", required=True, help="CFDDEM_INSTALL_PYTHONDIR of the build")
    parser.add_argument("--cc")
    parser.add_argument("--cxx")
    ARGS = parser.parse_args()
    suite = unittest.TestSuite([InstalledTree(f"test_{ARGS.mode}")])
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    return 0 if result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
