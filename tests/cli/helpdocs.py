#!/usr/bin/env python3
"""`levitator --help`, README.md and docs/levitator.1 name the same commands and
options, driven by the help output so that a new command is
covered once it is in --help.  Usage:
    helpdocs.py HELP.txt README.md levitator.1
Compared per command: the options of its synopsis in --help, of its line in
the README's usage block (the code block under "## Use"), and of its SYNOPSIS
entry in the man page; every option of --help also appears in the man page's
OPTIONS section.  Prints one line per difference; exit 1 on any."""
import re
import sys

OPT = re.compile(r"--[a-z][a-z-]*")


def synopses(lines, start):
    """{command: set of options} from synopsis lines: a line holding
    'levitator CMD' starts a command, lines after it continue it."""
    out, cur = {}, None
    for line in lines:
        m = re.search(r"levitator ([a-z][a-z-]*)\b", line)
        if re.search(r"levitator --", line):   # levitator --help | --version
            cur = None
            continue
        if m and not line.strip().startswith("`"):
            cur = m.group(1)
            out.setdefault(cur, set())
            line = line[m.end():]
        elif start and not line.startswith(" "):
            cur = None
        if cur:
            out[cur] |= set(OPT.findall(line))
    return out


def help_synopses(text):
    lines = []
    for line in text.splitlines():
        if not line.strip():
            break   # the synopsis ends at the first empty line
        lines.append(line)
    s = synopses(lines, False)
    s.pop("--help", None)
    return s


def readme_synopses(text):
    m = re.search(r"^## Use\n(.*?)(?=^\S)", text, re.S | re.M)
    if not m:
        return None
    block = [l for l in m.group(1).splitlines() if l.startswith("    ")]
    return synopses(block, False)


def man_text(s):
    return s.replace("\\-", "-").replace("\\&", "")


def man_synopses(text):
    m = re.search(r"^\.SH SYNOPSIS\n(.*?)^\.SH ", text, re.S | re.M)
    out, cur = {}, None
    for line in man_text(m.group(1) if m else "").splitlines():
        c = re.match(r"\.B levitator ([a-z][a-z-]*)", line)
        if c:
            cur = c.group(1)
            out.setdefault(cur, set())
            continue
        if line.startswith(".br"):
            cur = None
        elif cur:
            out[cur] |= set(OPT.findall(line))
    return out


def main(argv):
    help_txt, readme, man = (open(p).read() for p in argv[1:4])
    h = help_synopses(help_txt)
    r = readme_synopses(readme)
    ms = man_synopses(man)
    opts_sec = re.search(r"^\.SH OPTIONS\n(.*?)^\.SH ", man, re.S | re.M)
    man_opts = set(OPT.findall(man_text(opts_sec.group(1)))) if opts_sec else set()
    bad = []
    if r is None:
        bad.append("README.md: no usage block under '## Use'")
        r = {}
    for name, got in (("README.md usage", r), ("levitator.1 SYNOPSIS", ms)):
        for cmd in sorted(set(h) | set(got)):
            if cmd not in got:
                bad.append(f"{name}: no 'levitator {cmd}' (it is in --help)")
                continue
            if cmd not in h:
                bad.append(f"{name}: 'levitator {cmd}' is not in --help")
                continue
            for o in sorted(h[cmd] - got[cmd]):
                bad.append(f"{name}: levitator {cmd}: {o} is missing (in --help)")
            for o in sorted(got[cmd] - h[cmd]):
                bad.append(f"{name}: levitator {cmd}: {o} is not in --help")
    for cmd in sorted(h):
        for o in sorted(h[cmd] - man_opts):
            bad.append(f"levitator.1 OPTIONS: {o} (levitator {cmd}) is not described")
    for line in bad:
        print(line)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
