# expect: 2: anchors and aliases
base: &base {n_bars: 4}
ladder:
  <<: *base
root: {idle: {duration_s: 1.0}}
