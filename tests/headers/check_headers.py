#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 The ifs authors
# Checks on the public headers under include/ifs, run as ctests (tests/CMakeLists.txt):
#   eigen-only INCLUDE_DIR MODULE...  the headers of these modules (and their umbrellas
#                                     include/ifs/MODULE.hpp) include only the C++ standard
#                                     library, Eigen and the headers of these modules: no OpenCV,
#                                     FLANN, nanoflann, OpenNI2, nlohmann-json, GoogleTest, ...
#   no-cycles INCLUDE_DIR             no include cycle among the ifs headers
#   umbrellas INCLUDE_DIR MODULE...   include/ifs/MODULE.hpp exists and includes exactly the
#                                     headers include/ifs/MODULE/*.hpp
# Each exits 1 with one line per violation, 0 when all is well.
import os
import re
import sys

INCLUDE_RE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
# Named in the message: the adaptors' libraries an Eigen-only header must not pull in.
KNOWN_FOREIGN = re.compile(r'^(opencv2?/|flann/|nanoflann|OpenNI|Oni|XnOS|PS1080|nlohmann/|gtest/|gmock/|CLI/|'
                           r'ifs/(opencv|flann|nanoflann|openni2|testing|odometry)/)')


def includes(path):
    """(kind, target, line number) of every #include of a file."""
    out = []
    with open(path, encoding='utf-8') as f:
        for n, line in enumerate(f, 1):
            m = INCLUDE_RE.match(line)
            if m:
                out.append((m.group(1), m.group(2).strip(), n))
    return out


def module_headers(root, module):
    d = os.path.join(root, 'ifs', module)
    if not os.path.isdir(d):
        return []
    return sorted('ifs/%s/%s' % (module, f) for f in os.listdir(d) if f.endswith('.hpp'))


def all_headers(root):
    out = []
    for dirpath, _, files in os.walk(os.path.join(root, 'ifs')):
        for f in files:
            if f.endswith('.hpp'):
                out.append(os.path.relpath(os.path.join(dirpath, f), root).replace(os.sep, '/'))
    return sorted(out)


def resolve(root, header, kind, target):
    """The include's path relative to root when it is an ifs header, else None."""
    if kind == '"':
        local = os.path.normpath(os.path.join(os.path.dirname(header), target)).replace(os.sep, '/')
        if os.path.isfile(os.path.join(root, local)):
            return local
    if target.startswith('ifs/') and os.path.isfile(os.path.join(root, target)):
        return target
    return None


COMPILER_INTRINSICS = {'immintrin.h'}


def check_eigen_only(root, modules):
    allowed_ifs = tuple('ifs/%s/' % m for m in modules) + tuple('ifs/%s.hpp' % m for m in modules)
    headers = [h for m in modules for h in module_headers(root, m)]
    headers += ['ifs/%s.hpp' % m for m in modules if os.path.isfile(os.path.join(root, 'ifs', m + '.hpp'))]
    bad = []
    for h in headers:
        for kind, target, n in includes(os.path.join(root, h)):
            ifs = resolve(root, h, kind, target)
            if ifs is not None:
                ok = ifs.startswith(allowed_ifs)
            else:
                std = kind == '<' and '/' not in target and '.' not in target  # <vector>, <cmath>
                # The compiler's own x86 intrinsics (GCC and Clang ship them): no library.
                intrinsics = kind == '<' and target in COMPILER_INTRINSICS
                ok = std or intrinsics or (kind == '<' and target.startswith('Eigen/'))
            if not ok:
                why = 'a foreign library' if KNOWN_FOREIGN.match(target) else 'not std, Eigen or an Eigen-only module'
                bad.append('%s:%d: includes %s%s%s (%s)' % (h, n, kind, target, '>' if kind == '<' else '"', why))
    for b in bad:
        print(b)
    print('eigen-only: %d headers of %s checked, %d violations' % (len(headers), ', '.join(modules), len(bad)))
    return 1 if bad else 0


def check_cycles(root):
    headers = all_headers(root)
    graph = {h: sorted({r for r in (resolve(root, h, k, t) for k, t, _ in includes(os.path.join(root, h)))
                        if r is not None and r != h}) for h in headers}
    self_includes = [h for h in headers if any(resolve(root, h, k, t) == h for k, t, _ in includes(os.path.join(root, h)))]
    cycles = [[h, h] for h in self_includes]
    WHITE, GREY, BLACK = 0, 1, 2
    colour = {h: WHITE for h in headers}
    stack = []
    seen = set()

    sys.setrecursionlimit(10000)

    def visit(h):
        colour[h] = GREY
        stack.append(h)
        for n in graph[h]:
            if colour[n] == GREY:
                cyc = stack[stack.index(n):] + [n]
                key = frozenset(cyc)
                if key not in seen:
                    seen.add(key)
                    cycles.append(cyc)
            elif colour[n] == WHITE:
                visit(n)
        stack.pop()
        colour[h] = BLACK

    for h in headers:
        if colour[h] == WHITE:
            visit(h)
    for c in cycles:
        print('include cycle: ' + ' -> '.join(c))
    print('no-cycles: %d headers, %d include edges, %d cycles' % (len(headers), sum(len(v) for v in graph.values()),
                                                                 len(cycles)))
    return 1 if cycles else 0


def check_umbrellas(root, modules):
    bad = []
    for m in modules:
        umbrella = 'ifs/%s.hpp' % m
        path = os.path.join(root, umbrella)
        expected = set(module_headers(root, m))
        if not os.path.isfile(path):
            bad.append('%s: missing (the umbrella of include/ifs/%s/)' % (umbrella, m))
            continue
        got = {}
        for kind, target, n in includes(path):
            got[resolve(root, umbrella, kind, target) or target] = n
        for h in sorted(expected - set(got)):
            bad.append('%s: does not include <%s>' % (umbrella, h))
        for h in sorted(set(got) - expected):
            bad.append('%s:%d: includes <%s>, which is not a header of include/ifs/%s/' % (umbrella, got[h], h, m))
    for b in bad:
        print(b)
    print('umbrellas: %s checked, %d problems' % (', '.join(modules), len(bad)))
    return 1 if bad else 0


def main(argv):
    if len(argv) < 3 or argv[1] not in ('eigen-only', 'no-cycles', 'umbrellas'):
        print(__doc__ or 'usage: check_headers.py eigen-only|no-cycles|umbrellas INCLUDE_DIR [MODULE...]')
        return 2
    root = argv[2]
    if argv[1] == 'eigen-only':
        return check_eigen_only(root, argv[3:])
    if argv[1] == 'no-cycles':
        return check_cycles(root)
    return check_umbrellas(root, argv[3:])


if __name__ == '__main__':
    sys.exit(main(sys.argv))
