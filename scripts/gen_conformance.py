#!/usr/bin/env python3
"""Writes tests/conformance/generated/ from the IceT API fact tables.

usage: scripts/gen_conformance.py [FACTS_DIR]   (default: ../shared/icet-api)

For every header of src/include it writes protos_<header>.c, a translation
unit that includes only that header and checks, against the facts:
  * the value (and IceTEnum type) of every constant the facts place there;
  * the prototype of every function the facts place there AND that the
    header declares (a function pointer of the fact's exact type is
    initialised with it, so a mismatch fails to compile under -Werror);
  * every function-like macro, function-pointer typedef and, for IceT.h,
    the member types and LP64 offsets of struct IceTCommunicatorStruct.
Constants of IceT.h are required (all of them are declared); functions that
the headers do not declare yet are listed as such and skipped.  Also writes
covered_functions.txt, the names the symbol test expects to find declared.
The build never runs this script and never reads the fact tables: rerun it
when a header or the facts change, and commit its output.
"""
import csv, os, re, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
INCLUDE = os.path.join(ROOT, "src", "include")
OUT = os.path.join(ROOT, "tests", "conformance", "generated")


def read_tsv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f, delimiter="\t", quoting=csv.QUOTE_NONE))


def declared_functions(text):
    """Names of the functions a header declares (not macros or inlines)."""
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    text = re.sub(r"\\\n", " ", text)
    text = re.sub(r"^\s*#[^\n]*", " ", text, flags=re.M)
    text = re.sub(r"static\s+inline[^;{]*\{[^}]*\}", " ", text)
    return set(re.findall(r"[\s*](icet\w+)\s*\(", text))


def c_ident(header):
    return re.sub(r"\W", "_", os.path.splitext(header)[0])


def main():
    facts = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        ROOT, "..", "shared", "icet-api")
    constants = read_tsv(os.path.join(facts, "constants.tsv"))
    functions = read_tsv(os.path.join(facts, "functions.tsv")) + \
        read_tsv(os.path.join(facts, "dev_functions.tsv"))
    types = read_tsv(os.path.join(facts, "types.tsv"))

    headers = sorted(h for h in os.listdir(INCLUDE) if h.endswith(".h"))
    declared = {}
    for h in headers:
        with open(os.path.join(INCLUDE, h)) as f:
            declared[h] = declared_functions(f.read())
    all_declared = set().union(*declared.values())

    os.makedirs(OUT, exist_ok=True)
    for old in os.listdir(OUT):
        os.remove(os.path.join(OUT, old))

    covered, report = set(), []
    for h in headers:
        ident = c_ident(h)
        body, checks = [], []
        # Constants: value, and IceTEnum type for the hex (cast) ones.
        for row in constants:
            if row["header"] != h:
                continue
            name, value = row["name"], row["value"]
            if re.fullmatch(r"0x[0-9A-Fa-f]+", value):
                checks.append("    CONF_ENUM(%s, %su);" % (name, value))
            elif re.fullmatch(r"-?[0-9]+", value):
                checks.append("    CONF_INT(%s, %s);" % (name, value))
        # Function-like macros.
        for row in functions:
            if row["header"] == h and row["return_type"] == "macro" \
                    and "Windows only" not in row["parameters"]:
                body.append("#ifndef %s\n#error \"%s does not define %s\"\n#endif"
                            % (row["name"], h, row["name"]))
        # Prototypes.
        protos = []
        for row in functions:
            if row["header"] != h or row["return_type"] == "macro":
                continue
            name = row["name"]
            if name not in all_declared:
                report.append("%s: %s not declared (%s), skipped"
                              % (h, name, row["since"]))
                continue
            if name not in declared[h]:
                report.append("%s: %s is declared in another header" % (h, name))
            params = row["parameters"].strip() or "void"
            # An implicit conversion, so a mismatch is a diagnostic.
            body.append("typedef %s (*conf_fn_%s)(%s);\n"
                        "static const conf_fn_%s conf_p_%s = %s;"
                        % (row["return_type"], name, params, name, name, name))
            protos.append(name)
            covered.add(name)
        # Function-pointer typedefs.
        for row in types:
            if row["header"] == h and row["kind"] == "function pointer typedef":
                sig = row["definition"].replace("(*)", "(*conf_type_%s)" % row["name"], 1)
                body.append("typedef %s;" % sig)
                checks.append("    { %s a_ = 0; conf_type_%s b_ = a_; (void)b_; }"
                              % (row["name"], row["name"]))
        # Communicator members, in upstream order.
        if h == "IceT.h":
            for row in types:
                m = re.fullmatch(r"IceTCommunicatorStruct\[upstream\]\.(\d+)\.(\w+)",
                                 row["name"])
                if not m:
                    continue
                member = m.group(2)
                offset = re.match(r"offset (\d+)", row["size_bytes"]).group(1)
                decl = row["definition"]
                if "(*%s)" % member in decl:
                    decl = decl.replace("(*%s)" % member, "(*conf_member_%s)" % member)
                else:
                    decl = re.sub(r"\b%s$" % member, "conf_member_" + member, decl)
                body.append("typedef %s;" % decl)
                checks.append("    CONF_MEMBER(%s, %s);" % (member, offset))

        lines = ["/* Generated by scripts/gen_conformance.py from the IceT API facts;",
                 " * do not edit.  Checks %s on its own. */" % h,
                 '#include "conformance.h"',
                 "#include <%s>" % h, ""]
        lines += body + [""]
        lines.append("int conf_header_%s(void)\n{\n    int failures = 0;" % ident)
        lines += checks
        if protos:
            lines.append("    {\n        const conf_function table[] = {")
            for name in protos:
                lines.append("            { \"%s\", (conf_any_fn)conf_p_%s },"
                             % (name, name))
            lines.append("        };")
            lines.append("        failures += conf_note_functions(table, "
                         "sizeof(table)/sizeof(table[0]));\n    }")
        lines.append("    return failures;\n}\n")
        with open(os.path.join(OUT, "protos_%s.c" % ident), "w") as f:
            f.write("\n".join(lines))

    for name in sorted(all_declared - covered):
        report.append("extension (not in the facts): %s" % name)
    with open(os.path.join(OUT, "covered_functions.txt"), "w") as f:
        f.write("# Generated by scripts/gen_conformance.py: functions the headers declared.\n")
        f.write("\n".join(sorted(all_declared)) + "\n")
    with open(os.path.join(OUT, "headers.h"), "w") as f:
        f.write("/* Generated by scripts/gen_conformance.py; do not edit. */\n")
        for h in headers:
            f.write("CONF_HEADER(%s)\n" % c_ident(h))
    print("\n".join(report))


if __name__ == "__main__":
    main()
