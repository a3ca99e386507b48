# expect: 2: bars 0 and 1 are 0.900 m apart; the robot spans at most
ladder: {bars_m: [0.0, 0.9, 1.2]}
start: {fixed_point: Z, support_bar: 1}
root: {idle: {duration_s: 1.0}}
