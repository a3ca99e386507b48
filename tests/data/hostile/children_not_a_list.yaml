# expect: 2: 'children' = 
root: {sequence: {memory: true, children: {success: {}}}}
