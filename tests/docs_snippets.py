#!/usr/bin/env python3
"""The docs' snippets that show what they print, run and compared with what the docs say
(ctest `docs_snippets`).

Covered:
  - README.md and docs/*.md, ```sh blocks: a `build/pathdeform ...` line followed by `# ...`
    lines (what it prints). Every ```yaml block whose first line is `# NAME.yaml` is written
    to NAME.yaml first, from the docs' own text (the README tutorial's box.yaml).
  - docs/scenario.md, the summary lines shown after "for example:": each is the line of the
    command in SUMMARY_COMMANDS (chosen by the output file the line names).
  - README.md, ```python blocks with `print(...)  # EXPECTED`: run with the built module
    (--pythonpath), the printed line compared with the comment's first word.

Compared: the printed line with the wall-clock fields masked ("in 12.6 ms", "0.316 s
compute"); everything else (status, iterations, clearances, endpoint error, max |u_perp|,
lengths, counts, simulated time, the output path) must be what the docs say. Commands run in
a fresh work folder, relative --out paths as the docs write them.
"""

import argparse
import os
import re
import shutil
import subprocess
import sys

# docs/scenario.md's example summary lines: the output file a line names -> the command
# (arguments after `pathdeform`) that prints it. "{source}" is the checkout.
SUMMARY_COMMANDS = {
    "out/depot/result.json": ["plan", "{source}/examples/depot_unicycle.yaml", "--out", "out/depot",
                              "--no-figures"],
    "out/box/result.json": ["deform", "box.yaml", "--out", "out/box", "--no-figures"],
    "out/demo/trace.json": ["demo", "--out", "out/demo", "--no-figures"],
}

TIMING = [
    (re.compile(r"\bin [0-9.]+(?:e[+-]?[0-9]+)? (?:ms|s|us|µs)(?=[;,])"), "in <time>"),
    (re.compile(r"\b[0-9.]+(?:e[+-]?[0-9]+)? s compute"), "<time> s compute"),
]


def mask(line):
    for pattern, replacement in TIMING:
        line = pattern.sub(replacement, line)
    return line.strip()


def fences(text):
    """(line number of the opening fence, language, lines) of every ``` block."""
    blocks, lang, start, body = [], None, 0, None
    for number, line in enumerate(text.splitlines(), 1):
        if line.startswith("```"):
            if body is None:
                lang, start, body = line[3:].strip(), number, []
            else:
                blocks.append((start, lang, body))
                body = None
        elif body is not None:
            body.append(line)
    return blocks


class Checker:
    def __init__(self, args):
        self.args = args
        self.failures = []
        self.checked = 0

    def run(self, argv, where):
        argv = [a.replace("{source}", self.args.source) for a in argv]
        try:
            done = subprocess.run([self.args.pathdeform] + argv, cwd=self.args.work,
                                  capture_output=True, text=True, timeout=120)
        except subprocess.TimeoutExpired:
            self.failures.append(f"{where}: pathdeform {' '.join(argv)}: no result in 120 s")
            return None
        if done.returncode not in (0, 1):
            self.failures.append(f"{where}: pathdeform {' '.join(argv)}: exit {done.returncode}: "
                                 f"{done.stderr.strip()}")
            return None
        return [line for line in done.stdout.splitlines() if line.strip()]

    def compare(self, where, expected, printed, command):
        self.checked += 1
        if mask(expected) != mask(printed):
            self.failures.append(f"{where}: `{command}`\n    the docs say: {expected}\n"
                                 f"    it prints:    {printed}")

    def sh_blocks(self, name, text):
        for start, lang, body in fences(text):
            if lang == "yaml" and body and re.fullmatch(r"#\s*[\w.-]+\.yaml\s*", body[0]):
                with open(os.path.join(self.args.work, body[0].lstrip("#").strip()), "w") as f:
                    f.write("\n".join(body) + "\n")
        for start, lang, body in fences(text):
            if lang not in ("sh", "bash", "console"):
                continue
            for i, line in enumerate(body):
                if not line.startswith("build/pathdeform "):
                    continue
                expected = []
                for follow in body[i + 1:]:
                    if not follow.startswith("# "):
                        break
                    expected.append(follow[2:])
                if not expected:
                    continue
                printed = self.run(line.split()[1:], f"{name}:{start + 1 + i}") or []
                for k, want in enumerate(expected):
                    got = printed[k] if k < len(printed) else "(nothing)"
                    self.compare(f"{name}:{start + 2 + i + k}", want, got, line)

    def summary_lines(self, name, text):
        lines = text.splitlines()
        for number, line in enumerate(lines, 1):
            if "unless `--quiet`, for example:" not in line:
                continue
            block = next(b for b in fences("\n".join(lines[number:])))
            for k, want in enumerate(block[2]):
                target = want.rsplit(" -> ", 1)[-1].strip()
                where = f"{name}:{number + block[0] + 1 + k}"
                if target not in SUMMARY_COMMANDS:
                    self.failures.append(f"{where}: no command known for a line ending in "
                                         f"'{target}' (tests/docs_snippets.py SUMMARY_COMMANDS)")
                    continue
                argv = SUMMARY_COMMANDS[target]
                printed = self.run(argv, where) or ["(nothing)"]
                self.compare(where, want, printed[0], "pathdeform " + " ".join(argv))

    def python_blocks(self, name, text):
        for start, lang, body in fences(text):
            if lang != "python" or not any(re.search(r"^print\(.*\)\s*#", l) for l in body):
                continue
            if not self.args.pythonpath:
                self.failures.append(f"{name}:{start}: a Python snippet, but no --pythonpath "
                                     "(build with PATHDEFORM_BUILD_PYTHON=ON)")
                continue
            expected = [l.split("#", 1)[1].split()[0] for l in body
                        if re.search(r"^print\(.*\)\s*#", l)]
            env = dict(os.environ, PYTHONPATH=self.args.pythonpath)
            done = subprocess.run([self.args.python, "-c", "\n".join(body)], cwd=self.args.work,
                                  env=env, capture_output=True, text=True, timeout=120)
            if done.returncode != 0:
                self.failures.append(f"{name}:{start}: the Python snippet fails: "
                                     f"{done.stderr.strip().splitlines()[-1:]}")
                continue
            printed = done.stdout.splitlines()
            for k, want in enumerate(expected):
                self.checked += 1
                got = printed[k].strip() if k < len(printed) else "(nothing)"
                if got != want:
                    self.failures.append(f"{name}:{start}: print #{k + 1}: the docs say {want}, "
                                         f"it prints {got}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pathdeform", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--pythonpath", default="")
    parser.add_argument("--python", default=sys.executable)
    args = parser.parse_args()
    args.pathdeform, args.source, args.work = (os.path.abspath(p) for p in
                                               (args.pathdeform, args.source, args.work))
    if args.pythonpath:
        args.pythonpath = os.path.abspath(args.pythonpath)
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    checker = Checker(args)
    docs = ["README.md"] + sorted(os.path.join("docs", f) for f in
                                  os.listdir(os.path.join(args.source, "docs")) if f.endswith(".md"))
    for name in docs:
        with open(os.path.join(args.source, name), encoding="utf-8") as f:
            text = f.read()
        checker.sh_blocks(name, text)
        checker.summary_lines(name, text)
        if name == "README.md":
            checker.python_blocks(name, text)
    print(f"docs_snippets: {checker.checked} printed lines compared, "
          f"{len(checker.failures)} differ")
    for failure in checker.failures:
        print("  " + failure)
    return 1 if checker.failures or checker.checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
