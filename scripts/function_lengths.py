#!/usr/bin/env python3
"""The longest function bodies of C++ sources (brace matching; lambdas count towards the function
that holds them). For before/after tables of a refactoring. Usage: function_lengths.py DIR... [-nN]"""
import re, sys, pathlib
args = [a for a in sys.argv[1:] if not a.startswith('-n')]
n = 25
for a in sys.argv[1:]:
    if a.startswith('-n'): n = int(a[2:])
rows = []
for d in args:
    for p in sorted(pathlib.Path(d).rglob('*.cpp')) + sorted(pathlib.Path(d).rglob('*.hpp')):
        text = p.read_text()
        # strip comments and strings
        t = re.sub(r'//[^\n]*', '', text)
        t = re.sub(r'/\*.*?\*/', lambda m: '\n' * m.group(0).count('\n'), t, flags=re.S)
        t = re.sub(r'R"\((.*?)\)"', lambda m: '""' + '\n' * m.group(0).count('\n'), t, flags=re.S)
        t = re.sub(r'"(\\.|[^"\\\n])*"', '""', t)
        t = re.sub(r"'(\\.|[^'\\\n])'", "''", t)
        depth = 0; stack = []
        i = 0; line = 1
        for i, c in enumerate(t):
            if c == '\n': line += 1
            elif c == '{':
                # header: text since previous ; { } at this point
                j = max(t.rfind(';', 0, i), t.rfind('}', 0, i), t.rfind('{', 0, i))
                head = t[j + 1:i].strip()
                is_fn = bool(re.search(r'\)\s*(const|noexcept|override|final|->[^{]*|\s)*$', head)) and not re.match(r'(if|for|while|switch|catch)\b', head.split('\n')[-1].strip()) and '=' not in head.split('(')[0]
                kind = 'fn' if (is_fn and all(s[0] != 'fn' for s in stack)) else 'blk'
                name = re.sub(r'\s+', ' ', head.split('(')[0]).split(' ')[-1] if kind == 'fn' else ''
                stack.append((kind, line, name))
            elif c == '}':
                if stack:
                    kind, l0, name = stack.pop()
                    if kind == 'fn': rows.append((line - l0 + 1, f'{p}:{l0}', name))
rows.sort(reverse=True)
for r in rows[:n]: print(f'{r[0]:5d}  {r[1]}  {r[2]}')
