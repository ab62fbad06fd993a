#!/usr/bin/env python3
"""Keeps the pages true to the build they describe.

Fails when a tracked page (every *.md outside committed run folders, and the man page
source) states
  (a) an ABI or project version, a find_package(SafeRLBench X.Y) request, a file format
      ("safe-rl-bench leaderboard N", "safe-rl-bench run N", ...) or a checkpoint magic
      that differs from the build's: the versions `safe-rl-bench --version` prints (checked
      against srl_plugin.h and CMakeLists.txt too), the format strings and the magic the
      code writes;
  (b) a repository path (in backticks or a code block) or a relative Markdown link that
      names nothing tracked.

usage: pages_test.py SAFE_RL_BENCH SOURCE_DIR
"""
import pathlib
import re
import subprocess
import sys

def tracked_files(root):
    out = subprocess.run(["git", "-C", str(root), "ls-files", "-z"], capture_output=True, text=True)
    if out.returncode != 0:
        print("skipped: not a git checkout, so the tracked pages are unknown")
        sys.exit(77)
    return [f for f in out.stdout.split("\0") if f]


def build_versions(binary, root):
    line = subprocess.run([binary, "--version"], capture_output=True, text=True, check=True).stdout
    m = re.match(r"safe-rl-bench (\d+\.\d+\.\d+) \(plugin ABI (\d+\.\d+),", line)
    if not m:
        sys.exit(f"FAIL: --version printed {line!r}")
    project, abi = m.groups()
    header = (root / "framework/include/srl/abi/srl_plugin.h").read_text()
    header_abi = ".".join(re.search(rf"#define SRL_ABI_VERSION_{part} (\d+)", header).group(1)
                          for part in ("MAJOR", "MINOR"))
    cmake = re.search(r"project\(safe_rl_bench VERSION (\d+\.\d+\.\d+)", (root / "CMakeLists.txt").read_text())
    errors = []
    if header_abi != abi:
        errors.append(f"the binary reports ABI {abi}, srl_plugin.h defines {header_abi}: rebuild")
    if cmake.group(1) != project:
        errors.append(f"the binary reports {project}, CMakeLists.txt says {cmake.group(1)}: rebuild")
    return project, abi, errors


def code_formats(root, files):
    """The format strings the code writes and reads: {"leaderboard": {"4"}, ...}, and the magic."""
    formats = {}
    # a string the code assigns or passes on, not one a docstring or help text mentions
    pattern = re.compile(r'[=,:({\[] *"safe-rl-bench ([a-z]+(?: [a-z]+)*) (\d+)"')
    for f in files:
        if not (f.startswith("framework/") or f.startswith("benchmarks/")) or not f.endswith((".cc", ".h", ".py")):
            continue
        for line in (root / f).read_text().splitlines():
            if line.lstrip().startswith(("//", "#", "*")):
                continue
            for name, number in pattern.findall(line):
                formats.setdefault(name, set()).add(number)
    magic = re.search(r'kMagic = "(SRLCKPT\d+)"', (root / "framework/host/checkpoint.cc").read_text()).group(1)
    return formats, magic


def example_requests(root):
    """What each example's CMakeLists.txt asks of find_package, by its project() name."""
    requests = {}
    for cmake in root.glob("examples/*/CMakeLists.txt"):
        text = cmake.read_text()
        request = re.search(r"find_package\(SafeRLBench (\d+\.\d+)", text)
        if request:
            requests[re.search(r"project\((\S+)", text).group(1)] = request.group(1)
    return requests


def version_errors(page, text, project, abi, formats, magic, requests):
    errors = []
    major_minor = ".".join(project.split(".")[:2])
    checks = [
        (r"\bABI (?:reference )?\(version (\d+\.\d+)\)", abi, "ABI version"),
        (r"srl_plugin\.h`,\s+currently (\d+\.\d+)", abi, "ABI version"),
        (r"\binto the (\d+\.\d+) host", abi, "host's ABI"),
        (r"\bplugin ABI (\d+\.\d+)", abi, "plugin ABI"),
        (r"\bsupports ABI (\d+\.\d+)", abi, "supported ABI"),
        (r"\d+\.\d+\.\d+ +ABI (\d+\.\d+) ", abi, "ABI of a plugin built against this tree"),
        (r"\bsafe-rl-bench (\d+\.\d+\.\d+) \(", project, "project version"),
        (r'\bmagic \(?["`](SRLCKPT\d+)["`]', magic, "checkpoint magic"),
    ]
    for pattern, want, what in checks:
        for m in re.finditer(pattern, text):
            if m.group(1) != want:
                errors.append(f"{page}:{line_of(text, m)}: {what} {m.group(1)}, the build's is {want}")
    # a find_package line inside a quoted example project is that example's request
    for m in re.finditer(r"find_package\(SafeRLBench (\d+\.\d+)", text):
        quoted = re.findall(r"project\((\S+)", text[text.rfind("```", 0, m.start()):m.start()])
        want = requests.get(quoted[-1], major_minor) if quoted else major_minor
        if m.group(1) != want:
            errors.append(f"{page}:{line_of(text, m)}: find_package(SafeRLBench {m.group(1)}), the package is {want}")
    for name, numbers in formats.items():
        for m in re.finditer(rf'["`]safe-rl-bench {name} (\d+)["`]', text):
            if m.group(1) not in numbers:
                errors.append(f"{page}:{line_of(text, m)}: format \"safe-rl-bench {name} {m.group(1)}\", "
                              f"the code's is {' or '.join(sorted(numbers))}")
    return errors


def line_of(text, match):
    return text.count("\n", 0, match.start()) + 1


def path_candidates(text):
    """(line, token) of every repository-path-like token in backticks or code blocks, and link targets."""
    spans, links = [], []
    in_fence = False
    for number, line in enumerate(text.splitlines(), 1):
        if line.lstrip().startswith("```"):
            in_fence = not in_fence
            continue
        if in_fence or line.startswith("    "):
            spans += [(number, token) for token in line.split()]
        else:
            spans += [(number, token) for span in re.findall(r"`([^`]+)`", line) for token in span.split()]
            links += [(number, target) for target in re.findall(r"\]\(([^)\s]+)\)", line)]
    return spans, links


def path_errors(page, text, tracked, top_level):
    errors = []
    folder = pathlib.PurePosixPath(page).parent
    here = {p.split("/")[len(folder.parts)] for p in tracked if folder.parts and p.startswith(f"{folder}/")}

    def exists(path):
        return path.rstrip("/") in tracked

    spans, links = path_candidates(text)
    for number, target in links:
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            continue
        path = str(pathlib.PurePosixPath(folder, target.split("#")[0]))
        if not exists(normalize(path)):
            errors.append(f"{page}:{number}: link ({target}) names nothing tracked")
    for number, token in spans:
        token = token.strip("'\"()[],;.:")
        token = re.sub(r":\d+$", "", token)
        if "/" not in token or re.search(r"[<>*{}$]|\.\.\.|://", token) or token.startswith(("/", "-")):
            continue
        first = token.split("/")[0]
        if first == "runs":  # a user's run folders (the grids' outputs), never tracked
            continue
        candidates = []
        if first in top_level:
            candidates.append(token)
        if first in here:
            candidates.append(f"{folder}/{token}")
        if candidates and not any(exists(normalize(c)) for c in candidates):
            errors.append(f"{page}:{number}: path {token} names nothing tracked")
    return errors


def normalize(path):
    parts = []
    for part in path.split("/"):
        if part == "..":
            parts = parts[:-1]
        elif part not in ("", "."):
            parts.append(part)
    return "/".join(parts)


def main():
    binary, root = sys.argv[1], pathlib.Path(sys.argv[2])
    files = tracked_files(root)
    tracked = set(files)
    for f in files:  # folders count as tracked too
        parts = f.split("/")
        tracked.update("/".join(parts[:i]) for i in range(1, len(parts)))
    top_level = {f.split("/")[0] for f in files}
    project, abi, errors = build_versions(binary, root)
    formats, magic = code_formats(root, files)
    requests = example_requests(root)
    pages = [f for f in files if (f.endswith(".md") and not re.match(r"results/.*/runs/", f)) or f.endswith(".1.in")]
    for page in pages:
        text = (root / page).read_text()
        errors += version_errors(page, text, project, abi, formats, magic, requests)
        if page.endswith(".md"):
            errors += path_errors(page, text, tracked, top_level)
    for error in errors:
        print(f"FAIL: {error}")
    print(f"{len(pages)} pages checked against safe-rl-bench {project}, ABI {abi}, problems found: {len(errors)}")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
