#!/usr/bin/python3
"""Print selected cases of the frequency-domain reference JSON as C++ initializers.

Usage (this is how the constants in tests/potential_admittance_test.cpp were produced):
  /usr/bin/python3 scripts/reference/emit_cpp_constants.py \
      scripts/reference/potential_reference_2d.json \
      scripts/reference/potential_reference_2d_complex_p.json \
      scripts/reference/potential_reference_3d.json
"""
import json
import sys

SELECT = [  # (mach, aspect_ratio, edges, p)
    (1.2, 0.0, "pinned", 0.05j), (1.2, 0.0, "pinned", 0.5j), (1.2, 0.0, "pinned", 2.0j),
    (1.6, 0.0, "clamped", 0.2j), (1.6, 0.0, "clamped", 1.0j), (2.0, 0.0, "pinned", 1.0j),
    (2.0, 0.0, "clamped", 0.05j),
    (1.2, 0.0, "pinned", 0.2 + 0.8j), (2.0, 0.0, "clamped", 0.2 + 0.8j),
    (1.2, 1.0, "pinned", 0.2j), (1.2, 1.0, "pinned", 2.0j), (1.6, 1.0, "clamped", 1.0j),
    (2.0, 1.0, "pinned", 0.0j), (2.0, 1.0, "clamped", 0.2j),
]


def main():
    cases = []
    for f in sys.argv[1:]:
        cases += json.load(open(f))["cases"]
    for (M, r, e, p) in SELECT:
        hit = [c for c in cases if c["mach"] == M and c["aspect_ratio"] == r and
               c["edges"] == e and abs(complex(*c["p"]) - p) < 1e-12]
        if not hit:
            print(f"// missing: M={M} r={r} {e} p={p}")
            continue
        c = hit[0]
        re = [x for row in c["re"] for x in row]
        im = [x for row in c["im"] for x in row]
        edge = "EdgeKind::Pinned" if e == "pinned" else "EdgeKind::Clamped"
        print(f"    {{{M}, {r}, {edge}, {c['nx']}, {c['ny']}, {{{p.real}, {p.imag}}},  // est. rel. err "
              f"{c['est_rel_err']:.1e}")
        print("     {" + ", ".join(f"{x:.12e}" for x in re) + "},")
        print("     {" + ", ".join(f"{x:.12e}" for x in im) + "}},")


if __name__ == "__main__":
    main()
