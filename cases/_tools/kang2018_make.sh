#!/bin/sh
# Rebuilds the reference and input files of the three Kang 2018 cases from
# the shared digitised files (cases/_tools/kang2018_digitised.py). The data
# columns keep their SAE J211 axes (x forward, y right, z down); each
# case.toml channel maps the model's axes onto them (sign).
set -e
D=${1:-/work/shared/data/kang2018-pmhs-head-neck}
T=$(dirname "$0")/kang2018_digitised.py
C=$(dirname "$0")/..
P=$D/sled_pulse_curve1500.csv
python3 "$T" "$D/side.csv" --out "$C/kang2018-side" --pulse "$P" \
  --map ax=head_accel_y:g:1 --map az=head_accel_z:g:1 --map rotx=head_rot_x:deg:1 \
  --map "Mx=base_moment_x:N m:1" --map Fy=base_force_y:N:1 --map Fz=base_force_z:N:1
python3 "$T" "$D/oblique.csv" --out "$C/kang2018-oblique" --pulse "$P" \
  --map ax=head_accel_x:g:1 --map ay=head_accel_y:g:1 --map az=head_accel_z:g:1 \
  --map rotx=head_rot_x:deg:1 --map roty=head_rot_y:deg:1 --map rotz=head_rot_z:deg:1 \
  --map "Mx=base_moment_x:N m:1" --map "My=base_moment_y:N m:1" --map "Mz=base_moment_z:N m:1" \
  --map Fx=base_force_x:N:1 --map Fy=base_force_y:N:1 --map Fz=base_force_z:N:1
python3 "$T" "$D/front.csv" --mode corridors --out "$C/kang2018-front" --pulse "$P" \
  --map acc_x=head_accel_x:g:1 --map acc_z=head_accel_z:g:1 --map force_x=base_force_x:N:1 \
  --map force_z=base_force_z:N:1 --map rot_y=head_rot_y:deg:1 --map "mom_y=base_moment_y:N m:1"
python3 "$T" "$D/twist.csv" --mode twist --out "$C/kang2018-twist" --t-end 199 \
  --twist "$D/twist_curve1510.csv" --map rot=base_rot_z:deg:1 --map "mom=base_moment_z:N m:1"
