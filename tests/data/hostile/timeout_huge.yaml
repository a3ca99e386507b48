# expect: 2: 'duration_s' = 1000000000.0
root: {timeout: {duration_s: 1.0e+9, child: {success: {}}}}
