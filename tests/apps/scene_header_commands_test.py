#!/usr/bin/env python3
"""Every command a shipped scene's header comment gives runs as written, and every `sph run` / `sph info` and analysis
command the README and docs/*.md give names what exists.

- Each `--set ...` group (a resolution, a variant) is accepted by `sph info SCENE --set ...` (the scene with those
  overrides parses and its estimate is made), and the overridden scene is built (`sph info --build`) when it holds at
  most BUILD_LIMIT particles, so a spacing that does not fit a container is caught too.
- Each analysis command (`/usr/bin/python3 tools/X.py out/<scene>... [options]`) names a script that exists, reads the
  output directory `sph run SCENE` writes by default (out/<scene name>), and uses only options the script accepts
  (its --help). The scripts themselves are run on real output by tests/apps/sph_cli_test.sh and the docs' commands.
- In the README and docs/*.md, each `sph run SCENE ...` or `sph info SCENE ...` with a literal scene (a name or a
  path, not a placeholder or a shell variable) is accepted by `sph info SCENE` with its literal `--set` overrides, and
  each `/usr/bin/python3 tools/X.py` or `bench/X.py` names a script that exists and whose --help has the options used.

Usage: scene_header_commands_test.py SPH_EXECUTABLE SOURCE_DIR
"""
import pathlib
import re
import subprocess
import sys

BUILD_LIMIT = 150_000


def header(path):
    lines = []
    for line in path.read_text().splitlines():
        if not line.startswith("#"):
            break
        lines.append(line[1:].strip())
    return lines


def script_help(src, script, helps):
    if script not in helps:
        h = subprocess.run(["/usr/bin/python3", str(src / script), "--help"], capture_output=True, text=True)
        helps[script] = h.stdout if h.returncode == 0 else None
    return helps[script]


def check_docs(sph, src, failures, helps):
    checked = 0
    for doc in [src / "README.md"] + sorted((src / "docs").glob("*.md")):
        fenced = False
        for raw in doc.read_text().splitlines():
            if raw.lstrip().startswith("```"):
                fenced = not fenced
                continue
            # Only code: a fenced block's lines, or the `spans` of a prose line.
            for line in [raw] if fenced else re.findall(r"`([^`]+)`", raw):
                checked += check_line(sph, src, doc, line, failures, helps)
    return checked


def check_line(sph, src, doc, line, failures, helps):
    checked = 0
    for m in re.finditer(r"\bsph (?:run|info) ([^\s`|;&)]+)([^`|;&#]*)", line):
        scene, rest = m.group(1), m.group(2)
        if "$" in scene or scene.isupper() or scene.startswith("-"):
            continue  # a placeholder (SCENE, NAME) or a shell variable
        sets = [a for a in re.findall(r"--set\s+(\S+)", rest) if "$" not in a]
        checked += 1
        target = str(src / scene) if scene.endswith(".toml") else scene
        args = [sph, "info", target] + [a for s in sets for a in ("--set", s)]
        r = subprocess.run(args, capture_output=True, text=True)
        if r.returncode != 0:
            failures.append(f"{doc.name}: `sph info {scene} {' '.join('--set ' + s for s in sets)}` exit "
                            f"{r.returncode}: {r.stderr.strip()}")
    for m in re.finditer(r"/usr/bin/python3 ((?:tools|bench)/\S+\.py)([^`|;&#]*)", line):
        script, options = m.group(1), re.findall(r"(?<!\S)--[a-z-]+", m.group(2))
        checked += 1
        if not (src / script).is_file():
            failures.append(f"{doc.name}: {script} does not exist")
            continue
        text = script_help(src, script, helps)
        if text is None:
            failures.append(f"{doc.name}: {script} --help fails")
            continue
        for o in options:
            if o not in text:
                failures.append(f"{doc.name}: {script} has no option {o}")
    return checked


def main():
    sph, src = sys.argv[1], pathlib.Path(sys.argv[2])
    failures, checked = [], 0
    helps = {}
    for scene in sorted((src / "scenes").glob("*/*.toml")):
        name = scene.stem
        for line in header(scene):
            sets = re.findall(r"--set\s+([^\s)]+)", line)
            if sets:
                checked += 1
                args = [sph, "info", str(scene)] + [a for s in sets for a in ("--set", s)]
                r = subprocess.run(args, capture_output=True, text=True)
                if r.returncode != 0:
                    failures.append(f"{scene.name}: `sph info --set {' --set '.join(sets)}` exit {r.returncode}: "
                                    f"{r.stderr.strip()}")
                    continue
                m = re.search(r"^particles\s+(\d+)", r.stdout, re.M)
                if m and int(m.group(1)) <= BUILD_LIMIT:
                    b = subprocess.run(args + ["--build"], capture_output=True, text=True)
                    if b.returncode != 0:
                        failures.append(f"{scene.name}: `sph info --build --set {' --set '.join(sets)}` exit "
                                        f"{b.returncode}: {b.stderr.strip()}")
            m = re.search(r"/usr/bin/python3 (tools/\S+\.py)\s+(\S+)((?:\s+--[a-z-]+(?:\s+[0-9.]+)?)*)", line)
            if m:
                checked += 1
                script, out, options = m.group(1), m.group(2), re.findall(r"--[a-z-]+", m.group(3))
                if out.startswith("--"):  # a script that runs sph itself (tools/lecture_compare.py): no output read
                    options, out = [out] + options, None
                if not (src / script).is_file():
                    failures.append(f"{scene.name}: {script} does not exist")
                    continue
                if out is not None and not re.fullmatch(rf"out/{re.escape(name)}(/run\.h5)?", out):
                    failures.append(f"{scene.name}: {script} reads {out}, but `sph run {name}` writes out/{name}")
                if script not in helps:
                    h = subprocess.run(["/usr/bin/python3", str(src / script), "--help"], capture_output=True,
                                       text=True)
                    helps[script] = h.stdout if h.returncode == 0 else None
                if helps[script] is None:
                    failures.append(f"{scene.name}: {script} --help fails")
                    continue
                for o in options:
                    if o not in helps[script]:
                        failures.append(f"{scene.name}: {script} has no option {o}")
    checked += check_docs(sph, src, failures, helps)
    for f in failures:
        print("FAIL:", f)
    print(f"scene header commands: {checked} checked, {len(failures)} failed")
    return 1 if failures or checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
