#!/usr/bin/python3
"""The manual keeps up with the program (docs/, README.md).

    /usr/bin/python3 tests/docs/docs_test.py ANGUILLA SOURCE_DIR

1. docs/cli.md documents every subcommand and every option: `anguilla --help` and every
   subcommand's `--help` (recursively: `gait wave`, `gait solve`, ...) are read; each
   subcommand needs a heading of its own in docs/cli.md naming it (`anguilla gait solve`),
   and each of its options (long and short names), its positionals and every range its help
   prints ("[0, 100]") must appear in that section (the text under the heading up to the next
   heading of the same or a higher level, plus the text its enclosing headings have before
   their first sub-heading: a table shared by several subcommands sits there). `-h`, `--help`
   need only appear somewhere. A heading naming a subcommand that does not exist fails too.
2. docs/missions.md documents every Lua API function the runtime registers: a small test file
   run by `anguilla test` walks the real tables eel, mission, log, expect and sim (and checks
   the globals test, print and require) and prints every name with log.info into its
   transcript; each function needs a heading in docs/missions.md naming it (`eel.forward`,
   `test(`), and each value (eel.limits.forward) a mention. A heading naming an API function
   that does not exist fails too.
3. Every relative link in README.md and docs/*.md leads to a file that exists, and an anchor
   (#section) to a heading of that file.

Every missing name is listed (not just the first); exit 1 if any, else 0.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

NAME_CHAR = r"A-Za-z0-9_\-"


def fail_list():
    failures = []

    def add(message):
        failures.append(message)

    return failures, add


# ---------------------------------------------------------------------------- markdown
def headings(text):
    """[(level, heading text, line index)] of the ATX headings outside code blocks."""
    out = []
    fence = False
    for i, line in enumerate(text.splitlines()):
        if line.startswith("```"):
            fence = not fence
            continue
        if fence:
            continue
        m = re.match(r"^(#{1,6})\s+(.*?)\s*#*\s*$", line)
        if m:
            out.append((len(m.group(1)), m.group(2), i))
    return out


def slug(heading_text):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    s = heading_text.strip().lower()
    s = re.sub(r"[^\w\- ]", "", s)
    return s.replace(" ", "-")


def anchors(text):
    seen = {}
    out = set()
    for _, h, _ in headings(text):
        base = slug(h)
        n = seen.get(base, 0)
        out.add(base if n == 0 else f"{base}-{n}")
        seen[base] = n + 1
    return out


def section(text, index):
    """The text of heading `index` (into headings(text)): its own lines up to the next heading
    of the same or a higher level, plus each enclosing heading's lines before its first
    sub-heading."""
    lines = text.splitlines()
    hs = headings(text)
    level, _, start = hs[index]
    end = len(lines)
    for lv, _, ln in hs[index + 1:]:
        if lv <= level:
            end = ln
            break
    parts = ["\n".join(lines[start:end])]
    wanted = level
    for j in range(index - 1, -1, -1):
        lv, _, ln = hs[j]
        if lv < wanted:
            next_ln = hs[j + 1][2] if j + 1 < len(hs) else len(lines)
            parts.append("\n".join(lines[ln:next_ln]))
            wanted = lv
    return "\n".join(parts)


def mentions(text, name):
    return re.search(rf"(?<![{NAME_CHAR}]){re.escape(name)}(?![{NAME_CHAR}])", text) is not None


# ---------------------------------------------------------------------------- the CLI
def run_help(anguilla, path):
    r = subprocess.run([anguilla] + path + ["--help"], capture_output=True, text=True,
                       timeout=60)
    if r.returncode != 0:
        raise RuntimeError(f"`anguilla {' '.join(path + ['--help'])}` exited {r.returncode}: "
                           f"{r.stderr.strip()}")
    return r.stdout


RANGE_AT_END = re.compile(r"\s([\[(]-?[0-9.][0-9.e+\-]*, -?[0-9.][0-9.e+\-]*[\])])$")


def parse_help(text):
    """{'options': [(names, range or None)], 'positionals': [name], 'subcommands': [name]}.
    CLI11's layout: "Options:", "Positionals:", "Subcommands:" sections, one entry a line
    indented by two, its description after the name (wrapped lines indented further)."""
    out = {"options": [], "positionals": [], "subcommands": []}
    current = None
    entries = []
    for line in text.splitlines():
        m = re.match(r"^(Options|Positionals|Subcommands):\s*$", line)
        if m:
            current = m.group(1)
            continue
        if not line.strip():
            continue
        if not line.startswith(" "):
            current = None
            continue
        if current is None:
            continue
        if re.match(r"^  \S", line):
            entries.append([current, line.strip()])
        elif entries and entries[-1][0] == current:
            entries[-1][1] += " " + line.strip()
    for kind, body in entries:
        first = body.split()[0]
        if kind == "Subcommands":
            out["subcommands"].append(first)
        elif kind == "Positionals":
            out["positionals"].append(first)
        else:
            names = [n for n in first.split(",") if n.startswith("-")]
            m = RANGE_AT_END.search(body)
            out["options"].append((names, m.group(1) if m else None))
    return out


def read_page(path, add):
    if not os.path.exists(path):
        add(f"{os.path.basename(os.path.dirname(path))}/{os.path.basename(path)} does not exist")
        return ""
    return open(path, encoding="utf-8").read()


def check_cli(anguilla, doc_path, add):
    text = read_page(doc_path, add)
    hs = headings(text)
    path_headings = {}
    for i, (_, h, _) in enumerate(hs):
        for m in re.finditer(r"`anguilla((?: [a-z][a-z0-9\-]*)*)`", h):
            path = tuple(m.group(1).split())
            path_headings.setdefault(path, i)
    known = set()

    def walk(path):
        known.add(tuple(path))
        info = parse_help(run_help(anguilla, path))
        name = " ".join(["anguilla"] + path)
        if tuple(path) not in path_headings:
            add(f"docs/cli.md: no section for `{name}` (a heading naming it, e.g. ## `{name}`)")
            body = ""
        else:
            body = section(text, path_headings[tuple(path)])
        for names, rng in info["options"]:
            for n in names:
                if n in ("-h", "--help"):
                    if not mentions(text, n):
                        add(f"docs/cli.md: {n} is not mentioned anywhere")
                    continue
                if body and not mentions(body, n):
                    add(f"docs/cli.md, section `{name}`: option {n} is not mentioned")
            if rng and body and rng not in body:
                add(f"docs/cli.md, section `{name}`: option {'/'.join(names)}: its range {rng} "
                    f"(from --help) is not mentioned")
        for p in info["positionals"]:
            if body and not mentions(body, p):
                add(f"docs/cli.md, section `{name}`: positional argument {p} is not mentioned")
        for sub in info["subcommands"]:
            walk(path + [sub])

    walk([])
    for path in path_headings:
        if path not in known:
            add(f"docs/cli.md: a heading names `anguilla {' '.join(path)}`, which is no "
                f"subcommand (anguilla {' '.join(path)} --help does not exist)")
    return len(known)


# ---------------------------------------------------------------------------- the Lua API
WALK_LUA = r'''
-- Written by tests/docs/docs_test.py: prints every name of the mission API's tables.
local function walk(prefix, t, depth)
  local names = {}
  for k in pairs(t) do names[#names + 1] = tostring(k) end
  table.sort(names)
  for _, k in ipairs(names) do
    local v = t[k]
    if type(v) == "function" then
      log.info("API function " .. prefix .. k)
    elseif type(v) == "table" and depth < 3 then
      log.info("API table " .. prefix .. k)
      walk(prefix .. k .. ".", v, depth + 1)
    else
      log.info("API value " .. prefix .. k)
    end
  end
end
test("walk the mission API", function()
  for _, g in ipairs({"eel", "mission", "log", "expect", "sim"}) do
    local t = _G[g]
    if type(t) == "table" then walk(g .. ".", t, 0) else log.info("API missing " .. g) end
  end
  for _, g in ipairs({"test", "print", "require"}) do
    log.info("API global " .. g .. " " .. type(_G[g]))
  end
end)
'''


def walk_lua_api(anguilla):
    with tempfile.TemporaryDirectory(prefix="docs_test.") as tmp:
        lua = os.path.join(tmp, "walk_api.lua")
        transcript = os.path.join(tmp, "walk_api.jsonl")
        with open(lua, "w") as f:
            f.write(WALK_LUA)
        r = subprocess.run([anguilla, "test", lua, "-j", "1", "--transcript", transcript],
                           capture_output=True, text=True, timeout=120, cwd=tmp)
        if r.returncode != 0:
            raise RuntimeError(f"`anguilla test walk_api.lua` exited {r.returncode}: "
                               f"{r.stdout.strip()} {r.stderr.strip()}")
        functions, values, tables, missing, globals_ = set(), set(), set(), set(), {}
        for line in open(transcript):
            e = json.loads(line)
            if e.get("kind") != "log" or not e.get("message", "").startswith("API "):
                continue
            words = e["message"].split()
            if words[1] == "function":
                functions.add(words[2])
            elif words[1] == "value":
                values.add(words[2])
            elif words[1] == "table":
                tables.add(words[2])
            elif words[1] == "missing":
                missing.add(words[2])
            elif words[1] == "global":
                globals_[words[2]] = words[3]
        return functions, values, tables, missing, globals_


def check_lua_api(anguilla, doc_path, add):
    functions, values, tables, missing, globals_ = walk_lua_api(anguilla)
    for g in sorted(missing):
        add(f"the mission API has no table {g} any more (the walk found none): update "
            f"tests/docs/docs_test.py and docs/missions.md")
    for g in ("eel", "mission", "log", "expect", "sim"):
        if g not in missing and not any(f.startswith(g + ".") for f in functions):
            add(f"walking the mission API found no function in {g}: the walk itself is broken")
    for g, kind in sorted(globals_.items()):
        if kind == "function":
            functions.add(g)
        else:
            add(f"the mission global {g} is a {kind}, not a function")
    text = read_page(doc_path, add)
    heading_text = "\n".join(h for _, h, _ in headings(text))
    for f in sorted(functions):
        if "." in f:
            documented = re.search(rf"(?<![\w.]){re.escape(f)}(?![\w])", heading_text)
        else:
            documented = re.search(rf"(?<![\w.]){re.escape(f)}\(", heading_text)
        if not documented:
            add(f"docs/missions.md: the Lua function {f} has no heading of its own "
                f"(a heading naming it, e.g. #### `{f}(...)`)")
    for v in sorted(values):
        if not re.search(rf"(?<![\w.]){re.escape(v)}(?![\w])", text):
            add(f"docs/missions.md: the Lua value {v} is not mentioned")
    for m in re.finditer(r"(?<![\w.])((?:eel|mission|log|expect|sim)\.[a-z_]+)(?![\w.])",
                         heading_text):
        if m.group(1) not in functions and m.group(1) not in tables:
            add(f"docs/missions.md: a heading names {m.group(1)}, which the runtime does not "
                f"register")
    return len(functions)


# ---------------------------------------------------------------------------- links
def check_links(source_dir, add):
    pages = [os.path.join(source_dir, "README.md")]
    docs = os.path.join(source_dir, "docs")
    pages += sorted(os.path.join(docs, f) for f in os.listdir(docs) if f.endswith(".md"))
    count = 0
    for page in pages:
        text = open(page, encoding="utf-8").read()
        rel = os.path.relpath(page, source_dir)
        stripped = re.sub(r"```.*?```", "", text, flags=re.S)
        stripped = re.sub(r"`[^`\n]*`", "", stripped)
        for m in re.finditer(r"\]\(([^)\s]+)\)", stripped):
            target = m.group(1)
            if re.match(r"^[a-z]+:", target):
                continue
            count += 1
            file_part, _, anchor = target.partition("#")
            dest = page if not file_part else os.path.normpath(
                os.path.join(os.path.dirname(page), file_part))
            if not os.path.exists(dest):
                add(f"{rel}: link ({target}): {os.path.relpath(dest, source_dir)} does not exist")
                continue
            if anchor and dest.endswith(".md"):
                if anchor not in anchors(open(dest, encoding="utf-8").read()):
                    add(f"{rel}: link ({target}): no heading #{anchor} in "
                        f"{os.path.relpath(dest, source_dir)}")
    return count


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: docs_test.py ANGUILLA SOURCE_DIR")
    anguilla, source_dir = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    failures, add = fail_list()
    try:
        n_commands = check_cli(anguilla, os.path.join(source_dir, "docs", "cli.md"), add)
        n_functions = check_lua_api(anguilla, os.path.join(source_dir, "docs", "missions.md"),
                                    add)
    except (RuntimeError, OSError, subprocess.TimeoutExpired) as e:
        sys.exit(f"docs_test: cannot ask the program: {e}")
    n_links = check_links(source_dir, add)
    if failures:
        print(f"docs_test: {len(failures)} problem(s) in the manual:")
        for f in failures:
            print("  " + f)
        sys.exit(1)
    print(f"docs_test: {n_commands} subcommands with their options in docs/cli.md, "
          f"{n_functions} Lua API functions in docs/missions.md, {n_links} links: all "
          f"documented")


if __name__ == "__main__":
    main()
