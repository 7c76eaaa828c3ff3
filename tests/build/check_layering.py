#!/usr/bin/env python3
"""The layering check (DESIGN.md): a core target includes no DDS header, no node header and no
generated topic header; an in-process executable links no DDS library.

    check_layering.py --build BUILD --forbid-dir DIR --targets T... [--executables FILE...]

The includes are the compiler's own (Ninja's dependency log, `ninja -t deps`), so a header that
reaches a core through another header counts too. Exit status 1 names every violation; 2 when the
build tree cannot be read (no Ninja log, a target without compiled objects).
"""
import argparse
import re
import subprocess
import sys

# Fast DDS, Fast CDR and the project's node layer: what only a node may include.
FORBIDDEN_PATTERNS = (r"/fastdds/", r"/fastrtps/", r"/fastcdr/", r"/reloc/node/")
DDS_LIBRARIES = re.compile(r"lib(fastrtps|fastcdr|ddsc)\b")


def parse_deps(text):
    """Ninja's `-t deps` listing as {object: [header, ...]}."""
    deps = {}
    current = None
    for line in text.splitlines():
        if not line.strip():
            continue
        if not line.startswith((" ", "\t")):
            current = line.split(":", 1)[0]
            deps[current] = []
        elif current is not None:
            deps[current].append(line.strip())
    return deps


def objects_of(deps, target):
    marker = "CMakeFiles/%s.dir/" % target
    return [obj for obj in deps if obj.startswith(marker) or ("/" + marker) in obj]


def include_violations(deps, targets, forbidden_dirs):
    """(target, object, header) for every forbidden header; raises LookupError for a target
    without objects (nothing checked is not a pass)."""
    patterns = [re.compile(p) for p in FORBIDDEN_PATTERNS]
    prefixes = [d.rstrip("/") + "/" for d in forbidden_dirs]
    found = []
    for target in targets:
        objects = objects_of(deps, target)
        if not objects:
            raise LookupError("no compiled objects of %s in the dependency log" % target)
        for obj in objects:
            for header in deps[obj]:
                if any(p.search(header) for p in patterns) or header.startswith(tuple(prefixes)):
                    found.append((target, obj, header))
    return found


def linked_dds(readelf_output):
    """The DDS libraries among an executable's NEEDED entries (`readelf -d`)."""
    return [m.group(0) for line in readelf_output.splitlines() if "(NEEDED)" in line
            for m in [DDS_LIBRARIES.search(line)] if m]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", required=True)
    parser.add_argument("--forbid-dir", action="append", default=[])
    parser.add_argument("--targets", nargs="+", required=True)
    parser.add_argument("--executables", nargs="*", default=[])
    args = parser.parse_args()
    try:
        text = subprocess.run(["ninja", "-C", args.build, "-t", "deps"], check=True,
                              capture_output=True, text=True).stdout
        violations = include_violations(parse_deps(text), args.targets, args.forbid_dir)
    except (OSError, subprocess.CalledProcessError, LookupError) as e:
        print("check_layering: cannot check: %s" % e, file=sys.stderr)
        return 2
    shown = set()
    for target, obj, header in violations:
        if obj not in shown:  # the first forbidden header of each object: the one it included
            shown.add(obj)
            print("%s: %s includes %s" % (target, obj, header))
    for exe in args.executables:
        out = subprocess.run(["readelf", "-d", exe], check=True, capture_output=True,
                             text=True).stdout
        for library in linked_dds(out):
            violations.append(exe)
            print("%s links %s" % (exe, library))
    if violations:
        print("check_layering: %d violations: cores and in-process tools must not see DDS "
              "(DESIGN.md)" % len(violations), file=sys.stderr)
        return 1
    print("check_layering: %d targets include no DDS or node header; %d in-process executables "
          "link no DDS" % (len(args.targets), len(args.executables)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
