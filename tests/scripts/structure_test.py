#!/usr/bin/env python3
"""The layout rules of issue 25 items 3 and 5, checked on the sources (tests/CMakeLists.txt).

For every C++ file under src/<folder>/ (comments and string literals left out):
  namespace   each namespace it defines at file level is staygo::<folder> or inside it
              (staygo::storage::rows); src/core, the shared types every module uses, defines
              staygo itself and staygo::settings / staygo::limits (CORE_NAMESPACES). Allowed
              anywhere: the anonymous namespace, aliases (namespace fs = std::filesystem;) and
              blocks that only forward-declare another module's types (struct Plan;).
  cli11       CLI11 (<CLI/...>) is included only in src/cli.
  python_cli  nothing in src/python includes a header of src/cli.
  threads     std::thread, std::jthread and std::async appear only in src/core (the worker
              pool); std::thread::hardware_concurrency() creates nothing and is not counted.

Today's known violations are in ALLOWED, each with the helper / issue item that removes it. The
test fails on a violation not in ALLOWED and on an ALLOWED entry that no longer occurs, so the
list only shrinks: whoever removes a violation removes its entry.

Usage: structure_test.py SOURCE_DIR   (exit 0 clean, 1 with one line per finding)
"""
import re
import sys
from pathlib import Path

CORE_NAMESPACES = {"staygo", "staygo::settings", "staygo::limits"}

# (rule, file relative to src/): who removes it.
ALLOWED = {
    ("cli11", "python/options.hpp"): "app (issue 25.3: Python without CLI11)",
    ("python_cli", "python/env_core.hpp"): "app (issue 25.3: Python calls src/app, not src/cli)",
    ("python_cli", "python/module.cpp"): "app (issue 25.3: Python calls src/app, not src/cli)",
    ("threads", "benchmark/benchmark.cpp"): "app (issue 25.1: one worker pool in src/core)",
    ("threads", "benchmark/output.cpp"): "app (issue 25.1: one worker pool in src/core)",
    ("threads", "experiments/reproduce.cpp"): "app (issue 25.1: one worker pool in src/core)",
    ("threads", "report/report.cpp"): "app (issue 25.1: one worker pool in src/core)",
    ("threads", "sweep/merge.cpp"): "app (issue 25.1: one worker pool in src/core)",
    ("threads", "sweep/run.cpp"): "app (issue 25.1: one worker pool in src/core)",
}

RAW_STRING = re.compile(r'R"([^(\s]{0,16})\(')


def code_only(text):
    """The text with comments, string and character literals blanked (newlines kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif c == "R" and RAW_STRING.match(text, i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = RAW_STRING.match(text, i)
            end = text.find(")" + m.group(1) + '"', m.end())
            end = n if end < 0 else end + len(m.group(1)) + 2
            out.append('""' + "\n" * text.count("\n", i, end))
            i = end
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


NAMESPACE = re.compile(r"\bnamespace\s+([A-Za-z_][\w:]*)?\s*(=|\{)")
FORWARD = re.compile(r"^\s*((class|struct)\s+\w+|enum\s+(class\s+)?\w+(\s*:\s*[\w:]+)?)\s*;\s*$")


def file_level_namespaces(code):
    """(name, body, line) of each namespace block opened at file level."""
    found = []
    depth = 0
    i = 0
    while i < len(code):
        m = NAMESPACE.search(code, i)
        next_brace = min((p for p in (code.find("{", i), code.find("}", i)) if p >= 0), default=-1)
        if m and (next_brace < 0 or m.start() <= next_brace):
            if m.group(2) == "=":
                i = m.end()
                continue
            open_at = m.end() - 1
            if depth == 0:
                close = matching(code, open_at)
                found.append((m.group(1) or "", code[open_at + 1:close], code.count("\n", 0, m.start()) + 1))
            depth += 1
            i = open_at + 1
        elif next_brace >= 0:
            depth += 1 if code[next_brace] == "{" else -1
            i = next_brace + 1
        else:
            break
    return found


def matching(code, open_at):
    depth = 0
    for j in range(open_at, len(code)):
        if code[j] == "{":
            depth += 1
        elif code[j] == "}":
            depth -= 1
            if depth == 0:
                return j
    return len(code)


def only_forward_declarations(body):
    lines = [l for l in body.split("\n") if l.strip()]
    return bool(lines) and all(FORWARD.match(l) for l in lines)


def findings(src):
    out = []
    for path in sorted(src.rglob("*")):
        if path.suffix not in (".cpp", ".hpp", ".in") or not path.is_file():
            continue
        rel = path.relative_to(src).as_posix()
        folder = rel.split("/")[0]
        text = path.read_text(encoding="utf-8", errors="replace")
        code = code_only(text)
        for name, body, line in file_level_namespaces(code):
            if not name:
                continue  # the anonymous namespace: file-local
            if folder == "core":
                ok = name in CORE_NAMESPACES
            else:
                ok = name == f"staygo::{folder}" or name.startswith(f"staygo::{folder}::")
            if not ok and not only_forward_declarations(body):
                out.append(("namespace", rel, f"{rel}:{line}: namespace {name} in src/{folder} "
                            f"(expected {'staygo' if folder == 'core' else 'staygo::' + folder})"))
        for m in re.finditer(r"^\s*#\s*include\s*([<\"])([^>\"]+)[>\"]", text, re.M):
            header, line = m.group(2), text.count("\n", 0, m.start()) + 1
            if header.startswith("CLI/") and folder != "cli":
                out.append(("cli11", rel, f"{rel}:{line}: includes {header} (CLI11 only in src/cli)"))
            if folder == "python" and header.startswith("cli/"):
                out.append(("python_cli", rel, f"{rel}:{line}: src/python includes {header}"))
        if folder != "core":
            for m in re.finditer(r"\bstd::(thread|jthread|async)\b(?!::hardware_concurrency)", code):
                line = code.count("\n", 0, m.start()) + 1
                out.append(("threads", rel, f"{rel}:{line}: std::{m.group(1)} outside src/core"))
    return out


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: structure_test.py SOURCE_DIR")
    src = Path(sys.argv[1]) / "src"
    if not src.is_dir():
        sys.exit(f"{src}: no such folder")
    seen = set()
    failed = False
    for rule, rel, message in findings(src):
        seen.add((rule, rel))
        if (rule, rel) not in ALLOWED:
            print(f"structure: {message}")
            failed = True
    for (rule, rel), who in sorted(ALLOWED.items()):
        if (rule, rel) not in seen:
            print(f"structure: src/{rel} no longer breaks '{rule}': remove its ALLOWED entry "
                  f"(tests/scripts/structure_test.py; it was for {who})")
            failed = True
    if not failed:
        print(f"structure: ok ({len(ALLOWED)} known violations allowed, each with who removes it)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
