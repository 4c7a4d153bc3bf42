#!/usr/bin/env bash
# `stokes info` on corrupted files (issue #20): mutates the seed files of fuzz/corpus/ (meshes,
# images, volumes) N times each — truncations, byte flips, inserted and deleted bytes, numbers
# replaced by huge, negative or non-numbers, declared counts (PLY elements, OFF and MEDIT
# counts, .vol and image sizes, with the PNG checksum fixed) set far beyond the file — plus a
# few hand-made files (a PNG decompression bomb, counts of 10⁹ and 2⁶³), and runs
# `stokes info --json` on each under a 2 GiB address-space limit (`ulimit -v 2097152`) and a
# 10 s wall-clock limit. A run passes when it finishes in time and either exits 0 with
# exactly one JSON object on stdout, or exits 1 (bad input) with one line on stderr, no
# panic and no control character in it. Prints the counts and the slowest run; exits non-zero
# on any failure, listing the failing files (kept in the work directory).
#
# Usage: scripts/fuzz-info.sh [N] [STOKES]
#   N       mutants per seed file (default 200)
#   STOKES  the binary (default target/release/stokes, else target/debug/stokes)
# Environment: FUZZ_INFO_DIR (work directory, default a fresh mktemp -d), FUZZ_INFO_SEED
# (random seed, default 20).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
n="${1:-200}"
bin="${2:-}"
if [[ -z "$bin" ]]; then
    if [[ -x "$root/target/release/stokes" ]]; then
        bin="$root/target/release/stokes"
    else
        bin="$root/target/debug/stokes"
    fi
fi
[[ -x "$bin" ]] || { echo "no stokes binary at $bin (cargo build -p stokes-cli)" >&2; exit 2; }
work="${FUZZ_INFO_DIR:-$(mktemp -d)}"
mkdir -p "$work"

export FI_ROOT="$root" FI_N="$n" FI_BIN="$bin" FI_WORK="$work" FI_SEED="${FUZZ_INFO_SEED:-20}"
python3 - <<'PY'
import json, os, random, re, resource, struct, subprocess, sys, time, unicodedata, zlib

root, n, binary, work = os.environ["FI_ROOT"], int(os.environ["FI_N"]), os.environ["FI_BIN"], os.environ["FI_WORK"]
rng = random.Random(int(os.environ["FI_SEED"]))
corpus = os.path.join(root, "fuzz", "corpus")
# target dir -> (option of `stokes info`, how to find declared counts)
kinds = {"obj": "--mesh", "off": "--mesh", "ply_ascii": "--mesh", "ply_binary": "--mesh",
         "medit": "--mesh", "vol": "--volume", "png": "--image", "pnm": "--image"}
HUGE = [b"1000000000", b"4294967295", b"4294967296", b"9223372036854775807",
        b"18446744073709551615", b"99999999999999999999", b"-1", b"0", b"1e9", b"nan", b"x"]

def png_fix(data):
    """Recomputes the CRC of every complete PNG chunk (so that a changed IHDR is read)."""
    if not data.startswith(b"\x89PNG\r\n\x1a\n"):
        return data
    out, pos = bytearray(data[:8]), 8
    while pos + 12 <= len(data):
        ln = struct.unpack(">I", data[pos:pos + 4])[0]
        if pos + 12 + ln > len(data):
            break
        t, d = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + ln]
        out += data[pos:pos + 8] + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
        pos += 12 + ln
    return bytes(out + data[pos:])

def huge_count(data, kind):
    """Sets one declared count (or size) far beyond the file."""
    v = rng.choice(HUGE[:6])
    if kind in ("ply_ascii", "ply_binary"):
        pats = [rb"(element \w+ )(\d+)"]
    elif kind == "off":
        pats = [rb"(OFF\s+)(\d+)", rb"(OFF\s+\d+\s+)(\d+)"]
    elif kind == "medit":
        pats = [rb"((?i:vertices|triangles|quadrilaterals|tetrahedra|edges|corners)\s+)(\d+)"]
    elif kind == "vol":
        pats = [rb"((?i:[xyz]): *)(\d+)"]
    elif kind == "pnm":
        pats = [rb"(P\d\s+(?:#[^\n]*\n\s*)*)(\d+)", rb"(P\d\s+\d+\s+)(\d+)", rb"(WIDTH )(\d+)", rb"(HEIGHT )(\d+)"]
    elif kind == "png":
        if len(data) < 24:
            return data
        w = rng.choice([1 << 16, 1 << 20, 0x7fffffff, 100000])
        at = rng.choice([16, 20])
        return png_fix(data[:at] + struct.pack(">I", w) + data[at + 4:])
    else:  # obj: a face index far out of range
        return re.sub(rb"(f \d+ \d+ )(\d+)", lambda m: m.group(1) + v, data, count=1)
    pat = rng.choice(pats)
    ms = list(re.finditer(pat, data))
    if not ms:
        return data
    m = rng.choice(ms)
    return data[:m.start(2)] + v + data[m.end(2):]

def mutate(data, kind):
    op = rng.randrange(7)
    b = bytearray(data)
    if op == 0 and b:  # truncate
        return bytes(b[:rng.randrange(len(b))]), "truncate"
    if op == 1 and b:  # flip bytes
        for _ in range(rng.randint(1, 8)):
            b[rng.randrange(len(b))] = rng.randrange(256)
        return bytes(b), "flip"
    if op == 2:  # insert / delete
        for _ in range(rng.randint(1, 8)):
            i = rng.randrange(len(b) + 1)
            if rng.random() < 0.5 and i < len(b):
                del b[i]
            else:
                b[i:i] = bytes([rng.choice(b"0123456789 .-\n\x00\xff")])
        return bytes(b), "insert-delete"
    if op == 3:  # a number replaced
        ms = list(re.finditer(rb"\d+(?:\.\d+)?", data))
        if ms:
            m = rng.choice(ms)
            return data[:m.start()] + rng.choice(HUGE) + data[m.end():], "number"
    if op == 4:  # a chunk repeated
        if b:
            i = rng.randrange(len(b)); j = min(len(b), i + rng.randint(1, 64))
            b[j:j] = b[i:j] * rng.randint(1, 20)
        return bytes(b), "repeat"
    if op == 5 and kind == "png":  # flips inside the header, checksums fixed
        for _ in range(rng.randint(1, 4)):
            b[rng.randrange(8, min(len(b), 40))] = rng.randrange(256)
        return png_fix(bytes(b)), "png-header"
    return huge_count(data, kind), "huge-count"

def ext_of(kind, name):
    return os.path.splitext(name)[1]

cases = []
for kind in kinds:
    d = os.path.join(corpus, kind)
    for name in sorted(os.listdir(d)):
        seed = open(os.path.join(d, name), "rb").read()
        for i in range(n):
            data, how = mutate(seed, kind)
            if rng.random() < 0.3:  # a second mutation on top
                data, how2 = mutate(data, kind)
                how += "+" + how2
            cases.append((kind, "%s-%s-%04d%s" % (kind, os.path.splitext(name)[0], i, ext_of(kind, name)), data, how))

# hand-made: a decompression bomb (a 20000 x 20000 gray PNG of zeros in about 400 KB of zlib
# would need 400 MB of pixels and 3.2 GB of f64) and counts of 10^9 / 2^63
def chunk(t, d):
    return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
side = 20000
z = zlib.compressobj(9)
row = b"\x00" * (side + 1)
idat = b"".join(z.compress(row) for _ in range(side)) + z.flush()
bomb = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", side, side, 8, 0, 0, 0, 0)) + chunk(b"IDAT", idat) + chunk(b"IEND", b"")
cases.append(("png", "bomb-20000.png", bomb, "bomb"))
cases.append(("ply_ascii", "count-1e9.ply", b"ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n", "count"))
cases.append(("ply_binary", "count-2e63.ply", b"ply\nformat binary_little_endian 1.0\nelement vertex 9223372036854775807\nproperty float x\nproperty float y\nproperty float z\nelement face 9223372036854775807\nproperty list uchar int vertex_indices\nend_header\n" + b"\x00" * 12, "count"))
cases.append(("off", "count-1e9.off", b"OFF\n1000000000 1000000000 0\n0 0 0\n", "count"))
cases.append(("medit", "count-1e9.mesh", b"MeshVersionFormatted 2\nDimension 3\nVertices\n1000000000\n0 0 0 0\nEnd\n", "count"))
cases.append(("vol", "count-1e9.vol", b"X: 1000000000\nY: 1000000000\nZ: 1000000000\n.\n\x00", "count"))
cases.append(("pnm", "count-1e9.pgm", b"P5\n1000000000 1000000000\n255\n\x00", "count"))

failures, stats, slow = [], {"ok": 0, "error": 0}, []
start_all = time.time()
for kind, name, data, how in cases:
    path = os.path.join(work, name)
    with open(path, "wb") as f:
        f.write(data)
    cmd = "ulimit -v 2097152; exec \"$0\" info %s \"$1\" --json" % kinds[kind]
    t0 = time.time()
    try:
        p = subprocess.run(["bash", "-c", cmd, binary, path], capture_output=True, timeout=10)
        dt = time.time() - t0
        rc, out, err = p.returncode, p.stdout.decode("utf-8", "replace"), p.stderr.decode("utf-8", "replace")
    except subprocess.TimeoutExpired:
        failures.append((name, how, "over 10 s"))
        continue
    slow.append((dt, name))
    why = None
    if "panicked" in err or "RUST_BACKTRACE" in err:
        why = "panic: " + err.strip().splitlines()[0][:200]
    elif rc == 0:
        lines = [l for l in out.splitlines() if l.strip()]
        try:
            ok = len(lines) == 1 and isinstance(json.loads(lines[0]), dict)
        except ValueError:
            ok = False
        if ok and "error" not in json.loads(lines[0]):
            stats["ok"] += 1
        else:
            why = "exit 0 without one JSON report on stdout"
    elif rc == 1:
        # one line: one newline at the end, no other line break or control character that a
        # terminal would act on (\r, \x0b, \x1c, U+2028, ...)
        body = err[:-1] if err.endswith("\n") else err
        if not body.strip() or any(unicodedata.category(c) in ("Cc", "Zl", "Zp") and c != "\t" for c in body):
            why = "exit 1 without exactly one line on stderr: %r" % err[:200]
        else:
            stats["error"] += 1
    else:
        why = "exit %d: %s" % (rc, err.strip()[:200])
    if why:
        failures.append((name, how, why))
    else:
        os.remove(path)

total = time.time() - start_all
slow.sort(reverse=True)
print("stokes info on %d corrupted files (%d mutants per seed, %d seeds, 7 hand-made): "
      "%d reports (exit 0), %d errors (exit 1), %d failures; %.0f s in all, slowest %.2f s (%s), "
      "peak RSS %.0f MiB"
      % (len(cases), n, (len(cases) - 7) // max(n, 1), stats["ok"], stats["error"], len(failures),
         total, slow[0][0] if slow else 0, slow[0][1] if slow else "-",
         resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024))
kinds_count = {}
for _, _, _, how in cases:
    for h in set(how.split("+")):
        kinds_count[h] = kinds_count.get(h, 0) + 1
print("mutations (files with each): " + ", ".join("%s %d" % kv for kv in sorted(kinds_count.items())))
for name, how, why in failures:
    print("FAIL %s (%s): %s  [%s]" % (name, how, why, os.path.join(work, name)))
sys.exit(1 if failures else 0)
PY
