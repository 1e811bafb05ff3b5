#!/bin/bash
# docs/fit.md "Growth strata", the p/s question on a synthetic fold: fits with and without growth
# traces, noise 0.2 and 0.5, seeds 1-5.
# usage: scripts/growth_ps_study.sh [TRIDEM] [DIR] ["extra fit flags"]   (defaults: build/apps/tridem, growth-ps)
T=$(realpath "${1:-build/apps/tridem}"); TAG=${2:-growth-ps}; EXTRA=${3:-}
mkdir -p $TAG; cd $TAG
$T trishear --dip 45 --ps 2 --apex 60 --slip 26.4 --beds 2,6,10,14 --x-range -40,60 --dx 1 \
  --growth-rate 0.5 --growth-every 3 -o fold.csv
for noise in 0.2 0.5; do for seed in 1 2 3 4 5; do
  /usr/bin/python3 - "$noise" "$seed" <<'PY'
import csv, random, sys
noise, seed = float(sys.argv[1]), int(sys.argv[2])
rng = random.Random(seed)
rows = list(csv.DictReader(open('fold.csv')))
with open(f'pre-{noise}-{seed}.csv', 'w') as a, open(f'all-{noise}-{seed}.csv', 'w') as b:
    a.write('bed,x,y\n'); b.write('bed,x,y,deposition_slip\n')
    for r in rows:
        # A digitised point stays on its side of the fault (y = x below the final tip at
        # p/s x slip = 52.8 up the 45 deg fault from (0, 0)): resample noise that crosses it.
        x0, y0 = float(r['x']), float(r['y'])
        tip_y = 52.8 / 2 ** 0.5
        while True:
            x = x0 + rng.gauss(0, noise); y = y0 + rng.gauss(0, noise)
            if max(y0, y) >= tip_y or y0 == x0 or (y0 - x0) * (y - x) > 0: break
        if r['growth'] == '0': a.write(f"{r['bed']},{x!r},{y!r}\n")
        b.write(f"{r['bed']},{x!r},{y!r},{r['deposition_slip']}\n")
PY
  for kind in pre all; do
    OMP_NUM_THREADS=1 $T fit --traces $kind-$noise-$seed.csv --profile-ps 21 --bounds ps=1:3,slip=15:40,tip_x=-15:15,tip_y=-10:10 \
      --map 0 --json $EXTRA -o $kind-$noise-$seed.json > /dev/null 2>&1 || echo "fail $kind $noise $seed"
  done
done; done
