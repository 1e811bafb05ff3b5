#!/bin/bash
# docs/fit.md "Growth strata": p/s profile with and without growth traces on a synthetic fold.
T=/work/wt/growthfit/build/apps/tridem
$T trishear --dip 45 --ps 2 --apex 60 --slip 26.4 --beds 2,6,10,14 --x-range -40,60 --dx 1 \
  --growth-rate 0.5 --growth-every 3 -o fold.csv
for noise in 0.2 0.5; do for seed in 1 2 3; do
  /usr/bin/python3 - "$noise" "$seed" <<'PY'
import csv, random, sys
noise, seed = float(sys.argv[1]), int(sys.argv[2])
rng = random.Random(seed)
rows = list(csv.DictReader(open('fold.csv')))
with open(f'pre-{noise}-{seed}.csv', 'w') as a, open(f'all-{noise}-{seed}.csv', 'w') as b:
    a.write('bed,x,y\n'); b.write('bed,x,y,deposition_slip\n')
    for r in rows:
        x = float(r['x']) + rng.gauss(0, noise); y = float(r['y']) + rng.gauss(0, noise)
        if r['growth'] == '0': a.write(f"{r['bed']},{x!r},{y!r}\n")
        b.write(f"{r['bed']},{x!r},{y!r},{r['deposition_slip']}\n")
PY
  for kind in pre all; do
    OMP_NUM_THREADS=1 $T fit --traces $kind-$noise-$seed.csv --profile-ps 21 --bounds ps=1:3,slip=15:40,tip_x=-15:15,tip_y=-10:10 \
      --map 0 --json -o $kind-$noise-$seed.json > /dev/null 2>&1 || echo "fail $kind $noise $seed"
  done
done; done
