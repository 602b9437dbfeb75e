#!/usr/bin/env python3
"""The layering rules of docs/architecture.md, checked over the source tree (a ctest, `layering`).

Fails (exit 1, one line per violation: file, line, rule) when
  - a KOKKOS_LAMBDA or a Kokkos::parallel_* launch is outside kernels/ (tests/ and bench/ aside);
  - core/ includes kernels/, repro/ or experiments/;
  - kernels/ includes repro/ or experiments/;
  - repro/ includes kernels/ or experiments/ (it is host-only and reads files);
  - an experiments/ layer includes a layer above it: runtime < scenes < rocklab, studies < commands
    (rocklab and studies do not include each other);
  - anything outside experiments/commands/ (tests/ and experiments/main.cpp aside) includes experiments/commands/.
`--self-test` builds a small tree with one violation of each rule in a temporary folder and checks that each
is found, and that a clean tree passes.
"""
import os
import re
import sys
import tempfile

SOURCES = ('.cpp', '.hpp', '.h', '.cc')
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
LAUNCH = re.compile(r'\bKOKKOS_LAMBDA\b|\bKokkos::parallel_(for|reduce|scan)\b')
# experiments/ layers, bottom to top; a layer may include its own and those of lower rank
RANK = {'runtime': 0, 'scenes': 1, 'rocklab': 2, 'studies': 2, 'commands': 3}
TOP = ('core', 'kernels', 'repro', 'experiments', 'bench', 'tests')


def files(root):
    for top in TOP:
        for d, _, names in os.walk(os.path.join(root, top)):
            for n in sorted(names):
                if n.endswith(SOURCES):
                    p = os.path.join(d, n)
                    yield os.path.relpath(p, root).replace(os.sep, '/')


def layer_of(path):
    parts = path.split('/')
    if parts[0] == 'experiments' and len(parts) > 2:
        return parts[1]
    return None


def violations(root):
    out = []
    for f in sorted(files(root)):
        top = f.split('/')[0]
        with open(os.path.join(root, f), encoding='utf-8', errors='replace') as fh:
            lines = fh.read().split('\n')
        for k, line in enumerate(lines, 1):
            code = line.split('//')[0]
            if top not in ('kernels', 'tests', 'bench') and LAUNCH.search(code):
                out.append(f'{f}:{k}: a Kokkos kernel launched outside kernels/')
            m = INCLUDE.match(line)
            if not m:
                continue
            inc = m.group(1)
            itop = inc.split('/')[0]
            if top == 'core' and itop in ('kernels', 'repro', 'experiments'):
                out.append(f'{f}:{k}: core/ includes {inc} (core is the bottom layer)')
            if top == 'kernels' and itop in ('repro', 'experiments'):
                out.append(f'{f}:{k}: kernels/ includes {inc}')
            if top == 'repro' and itop in ('kernels', 'experiments'):
                out.append(f'{f}:{k}: repro/ includes {inc} (repro is host-only and reads files)')
            if inc.startswith('experiments/commands/') and top != 'tests' and f != 'experiments/main.cpp' \
                    and not f.startswith('experiments/commands/'):
                out.append(f'{f}:{k}: includes the CLI layer {inc} (nothing includes experiments/commands/)')
            a, b = layer_of(f), layer_of(inc) if itop == 'experiments' else None
            if a in RANK and b in RANK and a != b and RANK[b] >= RANK[a]:
                out.append(f'{f}:{k}: experiments/{a}/ includes the layer above or beside it: {inc}')
    return out


def self_test():
    cases = {
        'core/a.hpp': '#include "kernels/x.hpp"\n',
        'kernels/k.cpp': '#include "experiments/scenes/s.hpp"\nvoid f() { Kokkos::parallel_for(1, KOKKOS_LAMBDA(int) {}); }\n',
        'repro/r.cpp': '#include "kernels/engine.hpp"\n',
        'experiments/runtime/t.cpp': '#include "experiments/scenes/s.hpp"\n',
        'experiments/rocklab/c.hpp': '#include "experiments/commands/lab.hpp"\n',
        'experiments/studies/s.cpp': '#include "experiments/rocklab/c.hpp"\n',
        'experiments/scenes/f.cpp': 'auto y = KOKKOS_LAMBDA(int i) { return i; };\n',
        'bench/b.cpp': '#include "experiments/commands/run.hpp"\n',
        'tests/unit/t.cpp': '#include "experiments/commands/run.hpp"\nauto y = KOKKOS_LAMBDA(int i) { return i; };\n',
    }
    expected = {'core/a.hpp:1', 'repro/r.cpp:1', 'experiments/runtime/t.cpp:1', 'experiments/rocklab/c.hpp:1',
                'experiments/studies/s.cpp:1', 'experiments/scenes/f.cpp:1', 'bench/b.cpp:1', 'kernels/k.cpp:1'}
    with tempfile.TemporaryDirectory() as root:
        for p, text in cases.items():
            os.makedirs(os.path.join(root, os.path.dirname(p)), exist_ok=True)
            with open(os.path.join(root, p), 'w') as fh:
                fh.write(text)
        found = {':'.join(v.split(':')[:2]) for v in violations(root)}
        ok = found == expected
        print('self-test:', 'found every planted violation and no other' if ok else f'expected {sorted(expected)}, found {sorted(found)}')
        for p in cases:
            os.remove(os.path.join(root, p))
        clean = violations(root)
        ok = ok and not clean
    return 0 if ok else 1


def main():
    if sys.argv[1:] == ['--self-test']:
        return self_test()
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
    v = violations(root)
    for line in v:
        print(line)
    print(f'layering: {len(v)} violation(s)' if v else 'layering: every rule of docs/architecture.md holds')
    return 1 if v else 0


if __name__ == '__main__':
    sys.exit(main())
