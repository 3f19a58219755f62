#!/bin/sh
# The sanitizer job of CI (doc/Whisker_weaving/sanitize.md): builds
# whisker_weave and the reader fuzz driver with AddressSanitizer (+ leak
# checking) and UndefinedBehaviorSanitizer in a separate build folder, then
# runs (a) whisker_weave on every bad corpus input, (b) on the small corpus
# surfaces and a few small good ones, (c) the seeded fuzz smoke of the
# readers, in the background during (a) and (b) (both single-threaded: two
# cores). Fails on any sanitizer report, crash, hang or unexpected exit
# status, and prints a summary table (file, exit status, seconds).
#
# Usage: scripts/sanitize_check.sh [BUILD_DIR]   (default: build-asan)
# Environment:
#   WW_SKIP_INSTALL=1          do not run scripts/install_dependencies.sh (.ci/run: done already)
#   WW_SANITIZE_CXX=g++        the compiler (clang++ works too)
#   WW_FUZZ_ITERATIONS=50000   mutants of the fuzz smoke;  WW_FUZZ_SEED=20260101 its seed
#   WW_SANITIZE_TIMEOUT=600    seconds allowed per whisker_weave run (1800 with WW_SANITIZE_LARGE=1)
#   WW_SANITIZE_LARGE=1        also the large good surfaces: cylinder, box_holes, l_bracket
#                              (measured 69, 142 and 818 s under ASan: about 17 min more)
#   WW_SANITIZE_JOBS=N         build jobs (default: nproc)
set -eu
HERE="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="${1:-$HERE/build-asan}"
case "$BUILD" in /*) ;; *) BUILD="$(pwd)/$BUILD" ;; esac
CXX_COMPILER="${WW_SANITIZE_CXX:-g++}"
ITERATIONS="${WW_FUZZ_ITERATIONS:-50000}"
FUZZ_SEED="${WW_FUZZ_SEED:-20260101}"
if [ "${WW_SANITIZE_LARGE:-0}" = 1 ]; then TIMEOUT="${WW_SANITIZE_TIMEOUT:-1800}"; else TIMEOUT="${WW_SANITIZE_TIMEOUT:-600}"; fi
JOBS="${WW_SANITIZE_JOBS:-$(nproc)}"
DATA="$HERE/test/Whisker_weaving/data/corpus"

if [ "${WW_SKIP_INSTALL:-0}" != 1 ]; then "$HERE/scripts/install_dependencies.sh"; fi

# ---------------------------------------------------------------- build
SAN="-fsanitize=address,undefined -fno-sanitize-recover=all"
t0=$(date +%s)
cmake -S "$HERE" -B "$BUILD" \
  -DCMAKE_CXX_COMPILER="$CXX_COMPILER" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" \
  -DCMAKE_CXX_FLAGS="-fno-omit-frame-pointer $SAN" \
  -DCMAKE_EXE_LINKER_FLAGS="$SAN" \
  -DBUILD_TESTING=OFF \
  -DWHISKER_WEAVING_WITH_PYTHON=OFF \
  -DWHISKER_WEAVING_BUILD_FUZZ=ON
cmake --build "$BUILD" -j"$JOBS" --target whisker_weave fuzz_readers
t1=$(date +%s)
BIN="$BUILD/bin/whisker_weave"
FUZZ="$BUILD/test_bin/fuzz_readers"

# ---------------------------------------------------------------- run
# exitcode=99: a sanitizer's exit status, told apart from whisker_weave's own 1-4.
# max_allocation_size_mb: an allocation from an unchecked count is reported
# (allocation-size-too-big) instead of swapping the machine.
ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:exitcode=99:max_allocation_size_mb=2048:allocator_may_return_null=0"
UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:exitcode=99"
export ASAN_OPTIONS UBSAN_OPTIONS

LOGS="$BUILD/sanitize-logs"
rm -rf "$LOGS"
mkdir -p "$LOGS"
TABLE="$LOGS/summary.txt"
: >"$TABLE"
failures=0
REPORT_RE='runtime error:|ERROR: AddressSanitizer|ERROR: LeakSanitizer|LeakSanitizer|AddressSanitizer:|UndefinedBehaviorSanitizer|SUMMARY: .*Sanitizer'

now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", b - a }'; }

# row FILE STATUS SECONDS VERDICT
row() { printf '%-44s %6s %9s  %s\n' "$1" "$2" "$3" "$4" >>"$TABLE"; }

# sanitizer_report LOG: true (and prints the report) when LOG holds a sanitizer message
sanitizer_report() {
  if grep -Eq "$REPORT_RE" "$1"; then
    echo "---- sanitizer report in $1:"
    grep -E -A30 "$REPORT_RE" "$1" | head -60
    return 0
  fi
  return 1
}

# run_weave KIND REL EXPECTED_STATUSES [extra args]: KIND bad (no file may be
# left behind) or good (exit 0, a mesh written)
run_weave() {
  kind="$1" rel="$2" expected="$3"
  shift 3
  name="$(echo "$rel" | tr '/' '_')"
  dir="$LOGS/run_$name"
  mkdir -p "$dir"
  s=$(now)
  set +e
  (cd "$dir" && timeout "$TIMEOUT" "$BIN" "$DATA/$rel" -o out.vtk --report r.json --surface-out s.off --quiet "$@" \
    >"$LOGS/$name.out" 2>"$LOGS/$name.err")
  rc=$?
  set -e
  e=$(now)
  secs=$(elapsed "$s" "$e")
  verdict=ok
  if sanitizer_report "$LOGS/$name.err"; then
    verdict="FAIL: sanitizer report (see $LOGS/$name.err)"
  elif [ "$rc" = 124 ]; then
    verdict="FAIL: timed out after ${TIMEOUT} s"
  elif [ "$rc" -ge 128 ] || [ "$rc" = 99 ]; then
    verdict="FAIL: crashed (status $rc)"
  else
    case " $expected " in
      *" $rc "*) ;;
      *) verdict="FAIL: exit status $rc, expected $expected ($(head -c 300 "$LOGS/$name.err" | tr '\n' ' '))" ;;
    esac
  fi
  if [ "$verdict" = ok ] && [ "$kind" = bad ] && [ -n "$(ls -A "$dir")" ]; then
    verdict="FAIL: files left behind: $(ls -A "$dir" | tr '\n' ' ')"
  fi
  if [ "$verdict" = ok ] && [ "$kind" = refused ] && [ -e "$dir/out.vtk" ]; then
    verdict="FAIL: a mesh was written"
  fi
  if [ "$verdict" = ok ] && [ "$kind" = good ] && [ ! -s "$dir/out.vtk" ]; then
    verdict="FAIL: no mesh written"
  fi
  case "$verdict" in FAIL*) failures=$((failures + 1)); echo "$rel: $verdict" ;; esac
  row "$rel $*" "$rc" "$secs" "$verdict"
  rm -rf "$dir"
}

# (c) starts first, in the background (its seconds: the driver's own count)
WORK="$LOGS/fuzz-work"
mkdir -p "$WORK"
"$FUZZ" --seed "$FUZZ_SEED" --iterations "$ITERATIONS" --work-dir "$WORK" --time-limit 60 \
  "$DATA"/small/*.off "$DATA/good/box_1x1x1.off" "$DATA/good/box_2x2x2.off" "$DATA"/bad/*.off \
  >"$LOGS/fuzz.out" 2>"$LOGS/fuzz.err" &
fuzz_pid=$!
trap 'kill "$fuzz_pid" 2>/dev/null || true' EXIT INT TERM

echo "== (a) bad inputs (expected: exit 1, no file left behind)"
for f in "$DATA"/bad/*; do
  b="$(basename "$f")"
  if [ "$b" = odd_quad_count.off ]; then
    # rejected under --fixed-surface; the default mode may even the count (see corpus/README.md)
    run_weave bad "bad/$b" 1 --fixed-surface
  else
    run_weave bad "bad/$b" 1
  fi
done
# a solid with a through-hole under --fixed-surface: cut, then refused (exit 3)
run_weave refused genus/torus.off 3 --fixed-surface

echo "== (b) small surfaces (expected: exit 0)"
# times under ASan+UBSan: doc/Whisker_weaving/sanitize.md. The large good
# surfaces only with WW_SANITIZE_LARGE=1 (minutes each under ASan).
LARGE=""
if [ "${WW_SANITIZE_LARGE:-0}" = 1 ]; then LARGE="cylinder box_holes l_bracket"; fi
for f in "$DATA"/small/*.off; do run_weave good "small/$(basename "$f")" 0; done
for b in box_1x1x1 box_2x2x2 box_2x2x2_one_flipped box_3x4x5 box_6x2x3 box_10x10x10 bent_pipe $LARGE; do
  run_weave good "good/$b.off" 0
done
# a solid with a through-hole: cut along a disc, meshed, glued (handles.h)
run_weave good ../genus/ring.off 0
# a solid with a cavity: cut along an annulus into two balls, meshed, joined (internal/cavity_cut.h)
run_weave good ../multi/hollow_box.off 0

echo "== (c) fuzz smoke of the readers: $ITERATIONS mutants, seed $FUZZ_SEED (waiting for it)"
set +e
wait "$fuzz_pid"
rc=$?
set -e
trap - EXIT INT TERM
secs=$(sed -n 's/.* mutants in \([0-9.]*\) s .*/\1/p' "$LOGS/fuzz.out")
[ -n "$secs" ] || secs="?"
cat "$LOGS/fuzz.out" | grep -v '^  [0-9]*/[0-9]* mutants' || true
verdict=ok
if sanitizer_report "$LOGS/fuzz.err"; then
  verdict="FAIL: sanitizer report"
elif [ "$rc" != 0 ]; then
  verdict="FAIL: exit status $rc"
fi
if [ "$verdict" != ok ]; then
  failures=$((failures + 1))
  cat "$LOGS/fuzz.err" | grep -Ev "$REPORT_RE" | grep -v '^    #' | head -20 || true
  if [ -s "$WORK/current.txt" ]; then
    echo "the input being checked: $(cat "$WORK/current.txt")"
  fi
  echo "mutants left in $WORK: $(ls "$WORK" | grep -v current.txt | head -20 | tr '\n' ' ')"
fi
row "fuzz_readers ($ITERATIONS mutants)" "$rc" "$secs" "$verdict"

t2=$(date +%s)
echo
echo "== sanitizer check summary ($CXX_COMPILER $SAN; build $((t1 - t0)) s, runs $((t2 - t1)) s)"
printf '%-44s %6s %9s  %s\n' "file" "status" "seconds" "verdict"
cat "$TABLE"
if [ "$failures" -ne 0 ]; then
  echo "sanitize_check: $failures FAILED (logs in $LOGS)"
  exit 1
fi
echo "sanitize_check: all passed"
