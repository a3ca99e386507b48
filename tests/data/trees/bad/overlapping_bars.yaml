# expect: 2: bars at 0.340 m and 0.350 m overlap
ladder: {bars_m: [0.0, 0.34, 0.35]}
root:
  idle: {duration_s: 1}
