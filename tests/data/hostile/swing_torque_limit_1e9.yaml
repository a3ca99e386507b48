# expect: 3: swing: 'torque_limit_nm' = 1e+09 N m is beyond
ladder: {n_bars: 4, spacing_m: 0.34}
root: {swing: {behavior: BF, torque_limit_nm: 1.0e+9}}
