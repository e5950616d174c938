#!/usr/bin/env python3
"""Fills generated blocks of Markdown pages. Usage: fill_blocks.py GENERATOR WORK [--check] PAGE:BLOCK...
Each PAGE holds `<!-- BLOCK:begin (GENERATOR) -->` ... `<!-- BLOCK:end -->`; the text between becomes the file
WORK/BLOCK. With --check, changes nothing and exits 1 when a block differs from what it would be."""
import os
import sys


def main():
    generator, work = sys.argv[1:3]
    rest = sys.argv[3:]
    check = bool(rest) and rest[0] == "--check"
    targets = rest[1:] if check else rest
    failed = False
    for target in targets:
        page, block = target.rsplit(":", 1)
        text = open(page).read()
        begin, end = f"<!-- {block}:begin ({generator}) -->", f"<!-- {block}:end -->"
        if begin not in text or end not in text:
            sys.exit(f"{page}: no '{begin}' ... '{end}' block")
        head, rest_text = text.split(begin, 1)
        _, tail = rest_text.split(end, 1)
        new = head + begin + "\n\n" + open(os.path.join(work, block)).read().rstrip("\n") + "\n\n" + end + tail
        if check:
            if new != text:
                print(f"{page}: its {block} block differs from what the run files give (run {generator})")
                failed = True
        else:
            open(page + ".tmp", "w").write(new)
            os.replace(page + ".tmp", page)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
