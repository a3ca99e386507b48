# expect: 2: bars at 0.680 m and 0.340 m overlap or are out of order
ladder: {bars_m: [0.0, 0.68, 0.34]}
root: {idle: {duration_s: 1.0}}
