# expect: 2: 'duration_s' = 0
root: {timeout: {duration_s: 0, child: {success: {}}}}
