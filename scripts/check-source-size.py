#!/usr/bin/env python3
"""Source-size lint: every non-test C++ file at most --max-file-lines lines, every function body at most
--max-function-lines lines (issue 14: files and functions small enough to hold in one's head).

Function bodies are found with a brace-counting heuristic (comments, strings and character literals removed
first): a '{' opened at namespace or class scope whose header contains '(' and is not a namespace, class,
struct, enum, union or an initialiser ('= {') starts a function; its length is the number of lines from the
line of its header's name to the line of its closing '}'. Lambdas and blocks inside a function count towards
their function. Exit status 1 when anything is over, with one line per offender."""
import argparse
import pathlib
import re
import sys

SCOPE_KEYWORDS = re.compile(r"\b(namespace|class|struct|enum|union)\b")


def strip_code(text):
    """Comments, string and character literals replaced by spaces; newlines kept so line numbers hold."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == 'R' and text.startswith('R"', i):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if m:
                end = text.find(")" + m.group(1) + '"', i)
                end = n if end < 0 else end + len(m.group(1)) + 2
                out.append(re.sub(r"[^\n]", " ", text[i:end]))
                i = end
            else:
                out.append(c)
                i += 1
        elif c in "\"'":
            # A digit separator (1'000) is not a character literal.
            if c == "'" and i > 0 and text[i - 1].isalnum() and i + 1 < n and text[i + 1].isalnum():
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (min(j, n - 1) + 1 - i))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(code):
    """(name, first_line, last_line) of each function body at namespace or class scope."""
    result = []
    stack = []  # per open brace: 'scope' (namespace/class) or 'body' or 'other'
    header_start = 0
    i = 0
    depth_in_body = 0
    body_start = None
    for i, c in enumerate(code):
        if c in ";}" and depth_in_body == 0 and c == ";":
            header_start = i + 1
        if c == "{":
            if depth_in_body > 0:
                depth_in_body += 1
                continue
            header = code[header_start:i]
            is_scope = SCOPE_KEYWORDS.search(header) and "(" not in header.split("{")[-1].split(":")[0]
            is_function = ("(" in header and not SCOPE_KEYWORDS.search(header.split("(")[0])
                           and not re.search(r"=\s*$", header) and not re.search(r"\bextern\s*$", header)
                           and header.count("(") == header.count(")"))  # not a braced default argument
            if is_function and not is_scope:
                name_match = re.search(r"([~\w:<>]+)\s*\(", header)
                name = name_match.group(1) if name_match else "?"
                name_pos = header_start + (name_match.start() if name_match else 0)
                body_start = (name, code.count("\n", 0, name_pos) + 1)
                depth_in_body = 1
            else:
                stack.append("scope" if is_scope else "other")
                if not is_scope:
                    # An initialiser or enum body at scope level: skip it as one block.
                    depth_in_body = 1
                    body_start = None
            header_start = i + 1
        elif c == "}":
            if depth_in_body > 0:
                depth_in_body -= 1
                if depth_in_body == 0:
                    if body_start is not None:
                        result.append((body_start[0], body_start[1], code.count("\n", 0, i) + 1))
                    else:
                        stack.pop()
                    body_start = None
                    header_start = i + 1
            else:
                if stack:
                    stack.pop()
                header_start = i + 1
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("root", type=pathlib.Path, help="repository root")
    parser.add_argument("--dirs", nargs="+",
                        default=["balance", "wbc", "hal", "sim", "firmware", "models", "python"])
    parser.add_argument("--max-file-lines", type=int, default=600)
    parser.add_argument("--max-function-lines", type=int, default=120)
    parser.add_argument("--exclude", nargs="*", default=[],
                        help="paths (relative to root) not checked, e.g. files another change is rewriting")
    parser.add_argument("--report-all", action="store_true", help="print every file's and function's size")
    args = parser.parse_args()

    excluded = {pathlib.Path(p) for p in args.exclude}
    offenders = 0
    for top in args.dirs:
        for path in sorted((args.root / top).rglob("*")):
            if path.suffix not in (".cpp", ".hpp", ".h", ".cc") or not path.is_file():
                continue
            rel = path.relative_to(args.root)
            if "tests" in rel.parts or "test" in rel.parts or rel in excluded:
                continue
            text = path.read_text(encoding="utf-8", errors="replace")
            lines = text.count("\n")
            if lines > args.max_file_lines:
                print(f"{rel}: {lines} lines (limit {args.max_file_lines})")
                offenders += 1
            for name, first, last in functions(strip_code(text)):
                length = last - first + 1
                if length > args.max_function_lines or args.report_all:
                    print(f"{rel}:{first}: function {name} is {length} lines (limit {args.max_function_lines})")
                    offenders += length > args.max_function_lines
    if offenders:
        print(f"{offenders} over the limits")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
