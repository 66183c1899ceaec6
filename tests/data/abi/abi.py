#!/usr/bin/env python3
"""The C ABI of shorefix as a list of lines, and the check against the
committed list (tests/data/abi/shorefix-abi.txt; the policy: docs/c-abi.md,
"ABI policy").

    abi.py list  HEADER LIBRARY.so            # the list, to standard output
    abi.py check HEADER LIBRARY.so COMMITTED  # exit 1 if a committed line changed or is gone

The list, sorted, one fact a line:
    symbol NAME                    a function the shared library exports (nm -D --defined-only)
    function RET NAME(TYPES)       its prototype in the header, parameter names left out
    sizeof STRUCT N                from a C program compiled against the header
    alignof STRUCT N
    offsetof STRUCT.FIELD N        (N in bytes, on this machine)
    enum NAME VALUE                every enum constant (statuses included)
    define NAME VALUE              every #define constant but the version numbers

`check` passes when every committed line is in the new list; lines only in
the new list are additions, printed and allowed. A changed size, offset,
value or prototype is a line gone, so it fails.
"""
import os
import re
import subprocess
import sys
import tempfile


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def header_facts(header):
    text = strip_comments(open(header, encoding="utf-8").read())
    # C only: drop the C++ branches of `#ifdef __cplusplus` (typed enums).
    text = re.sub(r"#ifdef __cplusplus.*?#endif", "", text, flags=re.S)
    text = re.sub(r"#ifndef __cplusplus\n(.*?)#endif", r"\1", text, flags=re.S)
    lines = []
    for name, value in re.findall(r"^#define (SF_\w+) (.+)$", text, flags=re.M):
        if not name.startswith("SF_VERSION_"):
            lines.append(f"define {name} {value.strip()}")
    for body in re.findall(r"\benum \w+\s*\{(.*?)\}", text, flags=re.S):
        for name, value in re.findall(r"(SF_\w+)\s*=\s*(\d+)", body):
            lines.append(f"enum {name} {value}")
    structs = {}
    for name, body in re.findall(r"typedef struct (\w+) \{(.*?)\} \1;", text, flags=re.S):
        fields = []
        for decl in body.split(";"):
            decl = " ".join(decl.split())
            if not decl:
                continue
            m = re.match(r".*?(\w+)(\[\w+\])*$", decl)
            if not m:
                sys.exit(f"{header}: {name}: cannot read the field declaration {decl!r}")
            fields.append(m.group(1))
        structs[name] = fields
    protos = re.sub(r"\s+", " ", text)
    for ret, fname, params in re.findall(
        r"((?:const )?\w+ \**)(sf_\w+)\(([^)]*)\);", protos
    ):
        types = []
        for p in params.split(","):
            p = p.strip()
            if p == "void" or not p:
                types.append(p)
                continue
            # Drop the parameter's name: the identifier at the end.
            types.append(re.sub(r"\s*\b\w+$", "", p).replace(" *", "*"))
        ret = ret.strip().replace(" *", "*")
        lines.append(f"function {ret} {fname}({', '.join(types)})")
    return lines, structs


def layout_facts(header, structs, cc):
    prog = ["#include <stddef.h>", "#include <stdio.h>", f'#include "{os.path.abspath(header)}"',
            "int main(void) {"]
    for name, fields in structs.items():
        prog.append(f'printf("sizeof {name} %zu\\n", sizeof({name}));')
        prog.append(f'printf("alignof {name} %zu\\n", _Alignof({name}));')
        for f in fields:
            prog.append(f'printf("offsetof {name}.{f} %zu\\n", offsetof({name}, {f}));')
    prog += ["return 0;", "}"]
    with tempfile.TemporaryDirectory() as d:
        src = os.path.join(d, "layout.c")
        exe = os.path.join(d, "layout")
        open(src, "w").write("\n".join(prog) + "\n")
        subprocess.run([cc, "-std=c11", "-Wall", "-Werror", "-o", exe, src], check=True)
        out = subprocess.run([exe], check=True, capture_output=True, text=True).stdout
    return out.splitlines()


def symbol_facts(library):
    out = subprocess.run(["nm", "-D", "--defined-only", library], check=True,
                         capture_output=True, text=True).stdout
    return [f"symbol {f[2]}" for f in (l.split() for l in out.splitlines())
            if len(f) == 3 and f[1] == "T"]


def abi_list(header, library):
    lines, structs = header_facts(header)
    lines += layout_facts(header, structs, os.environ.get("CC", "cc"))
    lines += symbol_facts(library)
    return sorted(set(lines))


def main(argv):
    if len(argv) == 4 and argv[1] == "list":
        print("\n".join(abi_list(argv[2], argv[3])))
        return 0
    if len(argv) == 5 and argv[1] == "check":
        new = set(abi_list(argv[2], argv[3]))
        old = [l.strip() for l in open(argv[4], encoding="utf-8")
               if l.strip() and not l.startswith("#")]
        gone = [l for l in old if l not in new]
        added = sorted(new - set(old))
        for l in added:
            print(f"added: {l}")
        for l in gone:
            print(f"CHANGED OR GONE: {l}")
        print(f"abi: {len(old)} committed facts, {len(gone)} changed or gone, {len(added)} added")
        return 1 if gone else 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
