#!/bin/sh
# Bad input of the Kang 2018 digitised-file converter
# (cases/_tools/kang2018_digitised.py): each malformed file must stop it
# with exit 2 and "file:row N: reason" on stderr, and leave no output (not
# even a half-written file). A well-formed file (BOM, three header rows,
# NaN padding, irregular times, one back-step) converts, and its mean is
# the mean of the two curves interpolated at 0.1 ms (checked by value).
set -u
TOOL=${1:?usage: test_kang_digitised.sh path/to/kang2018_digitised.py}
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fails=0
good() {  # the well-formed file, with a BOM on the first cell
  printf '\357\273\277ax;ax;ax;ax\n1;1;2;2\nX;Y;X;Y\n-1;0;-2;0\n10;10;5;2\n8;8;20;4\n20;20;NaN;NaN\n'
}
expect_error() {  # name, expected "row N: text" fragment, file content on stdin
  cat > "$W/$1.csv"
  rm -rf "$W/out"
  python3 "$TOOL" "$W/$1.csv" --out "$W/out" --map ax=head_accel_y:g:1 --t-end 10 2> "$W/err" > /dev/null
  rc=$?
  if [ $rc -ne 2 ]; then echo "FAIL $1: exit $rc, expected 2"; fails=$((fails + 1)); fi
  if ! grep -q "$1.csv:$2" "$W/err"; then echo "FAIL $1: message '$(cat "$W/err")' lacks '$2'"; fails=$((fails + 1)); fi
  if [ -n "$(find "$W/out" -type f 2>/dev/null)" ]; then echo "FAIL $1: left output: $(find "$W/out" -type f)"; fails=$((fails + 1)); fi
}
good | sed 's/^10;10;5;2$/10;ten;5;2/' | expect_error not_a_number "row 5: column 2: 'ten' is not a number"
good | sed '2d' | expect_error no_pmhs_row "row 2: columns 1-2: PMHS"
good | sed 's/^X;Y;X;Y$/X;Y;Y;X/' | expect_error xy_swapped "row 3: columns 3-4: 'Y', 'X'; expected X then Y"
good | sed 's/^10;10;5;2$/10;NaN;5;2/' | expect_error x_without_y "row 5: ax PMHS 1: an X without its Y"
good | sed 's/^10;10;5;2$/NaN;NaN;5;2/' | expect_error after_padding "row 6: ax PMHS 1: a point after the NaN padding"
good | sed 's/^8;8;20;4$/8;8;20/' | expect_error ragged "row 6: 3 columns; expected 4"
printf 'ax;ax\n1;1\n' | expect_error too_short "row 2: 2 rows; expected three header rows"
good | sed 's/^1;1;2;2$/1;1;1;1/' | expect_error duplicate "row 2: columns 3-4: channel ax PMHS 1 a second time"
# The well-formed file converts. PMHS 1 sorted: (-1, 0), (8, 8), (10, 10), (20, 20); at 5 ms
# 8 * 6 / 9 = 5.33333. PMHS 2 at 5 ms: its point (5, 2). Mean 3.66667.
good > "$W/good.csv"
rm -rf "$W/out"
if ! python3 "$TOOL" "$W/good.csv" --out "$W/out" --map ax=head_accel_y:g:1 --t-end 10 > /dev/null 2> "$W/err"; then
  echo "FAIL good: $(cat "$W/err")"; fails=$((fails + 1))
else
  v=$(grep '^5.0,' "$W/out/reference/mean.csv" | cut -d, -f2)
  if [ "$v" != "3.66667" ]; then echo "FAIL good: mean at 5 ms is '$v', expected 3.66667"; fails=$((fails + 1)); fi
  grep -q "ax PMHS 1 -> head_accel_y: 4 digitised points, -1.0 .. 20.0 ms, 1 time back-steps sorted" \
    "$W/out/reference/conventions.txt" || { echo "FAIL good: conventions.txt"; fails=$((fails + 1)); }
fi
# Twist mode (twist.csv's layout: one header row of x;y pairs). A curve with
# too few points is refused with the file and the curve; a good one converts
# by value: rot at 5 ms between (0, 0) and (10, 20) is 10.
twist() { printf '\357\273\277rotation;torsion;rot_time;rot\n0;0;0;0\n10;1;10;20\n20;5;20;30\n30;9;30;35\n40;20;40;38\n'; }
twist | head -3 > "$W/twist_short.csv"
rm -rf "$W/out"
python3 "$TOOL" "$W/twist_short.csv" --mode twist --out "$W/out" --map rot=base_rot_z:deg:1 --t-end 10 2> "$W/err" > /dev/null
if [ $? -ne 2 ] || ! grep -q "twist_short.csv: curve rot has 2 points; expected at least 5" "$W/err" || [ -n "$(find "$W/out" -type f 2>/dev/null)" ]; then
  echo "FAIL twist_short: $(cat "$W/err")"; fails=$((fails + 1))
fi
twist > "$W/twist.csv"
rm -rf "$W/out"
if ! python3 "$TOOL" "$W/twist.csv" --mode twist --out "$W/out" --map rot=base_rot_z:deg:1 --t-end 10 > /dev/null 2> "$W/err"; then
  echo "FAIL twist: $(cat "$W/err")"; fails=$((fails + 1))
else
  v=$(grep '^5.0,' "$W/out/reference/mean.csv" | cut -d, -f2)
  if [ "$v" != "10" ]; then echo "FAIL twist: rot at 5 ms is '$v', expected 10"; fails=$((fails + 1)); fi
fi
[ $fails -eq 0 ] && echo "all Kang digitised-file checks pass"
exit $fails
