# expect: 3: merge keys (<<) are not allowed
ladder:
  <<: {n_bars: 4}
  spacing_m: 0.34
root: {idle: {duration_s: 1.0}}
