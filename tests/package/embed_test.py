"""The installed package, used as an application outside the repository would use it.

    embed_test.py install SOURCE_DIR BUILD_DIR   cmake --install into a temporary prefix
    embed_test.py deb SOURCE_DIR BUILD_DIR       cpack's .deb, its listing and control checked,
                                                 then unpacked and used as that prefix

Then, from that prefix alone: examples/embed is configured and built from its installed copy
(share/doc/staygo/examples/embed) with find_package(staygo) against the prefix only (the build
may not name the source or build tree), and run on a store; its advice must equal
`staygo advise --json` (the build tree's command: an independent path through the CLI) to the
last bit of every p̂, at two start times; then it flies a mission into a copy of the store, and
the store must pass `staygo history --check`, hold one more mission, and advise as the example
then does."""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

mode, source_dir, build_dir = sys.argv[1], os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3])
staygo_cli = os.path.join(build_dir, "staygo")
failures = []


def run(cmd, **kw):
    done = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if done.returncode != 0:
        sys.exit(f"FAILED ({done.returncode}): {' '.join(cmd)}\n{done.stdout}\n{done.stderr}")
    return done.stdout


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def version():
    for line in open(os.path.join(build_dir, "CMakeCache.txt")):
        if line.startswith("CMAKE_PROJECT_VERSION:STATIC="):
            return line.strip().split("=", 1)[1]
    sys.exit("no CMAKE_PROJECT_VERSION in the build's cache")


def deb_prefix(tmp):
    """cpack's package: name, listing, control fields; unpacked, its /usr is the prefix."""
    out = os.path.join(tmp, "packages")
    run(["cpack", "--config", os.path.join(build_dir, "CPackConfig.cmake"), "-G", "DEB", "-B", out])
    arch = run(["dpkg", "--print-architecture"]).strip()
    deb = os.path.join(out, f"staygo_{version()}_{arch}.deb")
    check(os.path.isfile(deb), f"cpack wrote {os.path.basename(deb)}")
    if not os.path.isfile(deb):
        sys.exit(1)
    print(f"package size: {os.path.getsize(deb)} bytes")
    listing = run(["dpkg-deb", "-c", deb])
    paths = {line.split()[-1] for line in listing.splitlines()}
    for p in ["./usr/bin/staygo", "./usr/lib/libstaygo.a", "./usr/include/staygo/staygo.hpp",
              "./usr/include/staygo/advisor/advisor.hpp", "./usr/lib/cmake/staygo/",
              "./usr/lib/cmake/staygo/staygoConfig.cmake",
              "./usr/lib/cmake/staygo/staygoConfigVersion.cmake",
              "./usr/lib/cmake/staygo/staygoTargets.cmake",
              "./usr/share/doc/staygo/examples/embed/CMakeLists.txt"]:
        check(p in paths, f"dpkg-deb -c lists {p}")
    check(not any("python" in p or "site-packages" in p for p in paths),
          "the package holds no Python module (its site path is the system's)")
    control = {}
    for line in run(["dpkg-deb", "-f", deb]).splitlines():
        if ":" in line and not line.startswith(" "):
            key, value = line.split(":", 1)
            control[key.strip()] = value.strip()
    check(control.get("Package") == "staygo", "Package: staygo")
    check(control.get("Version") == version(), f"Version: {version()}")
    check(control.get("Architecture") == arch, f"Architecture: {arch}")
    depends = [d.strip().split()[0] for d in control.get("Depends", "").split(",") if d.strip()]
    # dpkg-shlibdeps' run-time libraries of the command, and the library's -dev packages.
    for d in ["libc6", "libstdc++6", "libfmt9", "libsqlite3-0", "libtomlplusplus3",
              "libgeographiclib23", "zlib1g", "libeigen3-dev", "libfmt-dev", "libsqlitecpp-dev",
              "libgeographiclib-dev"]:
        check(d in depends, f"Depends names {d}")
    info = run(["dpkg-deb", "-I", deb])
    check("Depends:" in info and "staygo" in info, "dpkg-deb -I shows the control file")
    root = os.path.join(tmp, "root")
    run(["dpkg-deb", "-x", deb, root])
    return os.path.join(root, "usr")


def install_prefix(tmp):
    prefix = os.path.join(tmp, "prefix")
    for component in ["runtime", "development"]:
        run(["cmake", "--install", build_dir, "--prefix", prefix, "--component", component])
    for p in ["bin/staygo", "lib/libstaygo.a", "include/staygo/staygo.hpp",
              "lib/cmake/staygo/staygoConfig.cmake", "lib/cmake/staygo/staygoConfigVersion.cmake",
              "share/doc/staygo/examples/embed/embed.cpp"]:
        check(os.path.exists(os.path.join(prefix, p)), f"installed {p}")
    return prefix


def parse_embed(text):
    out = {"estimates": []}
    for line in text.splitlines():
        f = line.split()
        if f[0] == "estimate":
            p = float(f[3])
            out["estimates"].append((int(f[1]), int(f[2]), None if math.isnan(p) else p, f[4]))
        elif f[0] in ("missions", "day", "has_experience"):
            out[f[0]] = int(f[1])
    return out


def advise(store, start):
    a = json.loads(run([staygo_cli, "advise", "--db", store, "--plan", "paper", "--start", start,
                        "--json"]))
    return {"missions": a["missions"], "day": a["day"], "has_experience": int(a["has_experience"]),
            "estimates": [(e["poi"], e["hour"], e["p"], e["decision"]) for e in a["estimates"]]}


def same_advice(example, store, start, what):
    cli = advise(store, start)
    check(example == cli, f"{what}: the example's advice equals staygo advise --json "
          f"({len(cli['estimates'])} estimates, {cli['missions']} missions)")
    if example != cli:
        for a, b in zip(example["estimates"], cli["estimates"]):
            if a != b:
                print(f"  first difference: example {a}, staygo advise {b}")
                break


with tempfile.TemporaryDirectory(prefix="staygo-package.") as tmp:
    prefix = deb_prefix(tmp) if mode == "deb" else install_prefix(tmp)
    installed_cli = os.path.join(prefix, "bin", "staygo")
    example_src = os.path.join(prefix, "share", "doc", "staygo", "examples", "embed")
    example_build = os.path.join(tmp, "embed-build")
    # The prefix only: no package registry, no system staygo, nothing from this repository.
    run(["cmake", "-S", example_src, "-B", example_build, "-G", "Ninja",
         "-DCMAKE_BUILD_TYPE=Release", f"-DCMAKE_PREFIX_PATH={prefix}",
         "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF", "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON"])
    cache = open(os.path.join(example_build, "CMakeCache.txt")).read()
    check(f"staygo_DIR:PATH={prefix}/lib/cmake/staygo" in cache,
          "find_package(staygo) found the prefix's package")
    run(["cmake", "--build", example_build])
    commands = open(os.path.join(example_build, "compile_commands.json")).read()
    ninja = open(os.path.join(example_build, "build.ninja")).read()
    check(source_dir not in commands + ninja and build_dir not in commands + ninja,
          "the example's build names neither the source nor the build tree")
    embed = os.path.join(example_build, "staygo-embed")

    # A store made by the installed command (the README tour's campaign).
    store = os.path.join(tmp, "experience.db")
    run([installed_cli, "run", "--policy", "learned", "--world", "stable", "--scenario", "out",
         "--traces", "5-5", "--days", "0-20", "--csv", os.path.join(tmp, "run.csv"), "--db", store])
    for start in ["08:00", "14:30"]:
        same_advice(parse_embed(run([embed, store, "paper", start])), store, start,
                    f"start {start}")

    # A mission flown and recorded by the example, into a copy of the store.
    flown = os.path.join(tmp, "flown.db")
    shutil.copyfile(store, flown)
    events = "".join("1" if poi % 7 == 3 else "0" for poi in range(1, 51))
    recorded = run([embed, flown, "paper", "08:00", "--fly", events])
    check("recorded mission" in recorded, "the example recorded its mission: " +
          recorded.splitlines()[-1])
    check(subprocess.run([staygo_cli, "history", "--check", "--db", flown],
                         capture_output=True).returncode == 0,
          "staygo history --check: the store the example wrote is sound")
    after = parse_embed(run([embed, flown, "paper", "08:00"]))
    check(after["missions"] == advise(store, "08:00")["missions"] + 1,
          "the store holds one more mission")
    same_advice(after, flown, "08:00", "after the example's mission")

print(f"{len(failures)} failed" if failures else "all checks passed")
sys.exit(1 if failures else 0)
