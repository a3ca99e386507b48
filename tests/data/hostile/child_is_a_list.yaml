# expect: 2: 'child' = [
root: {inverter: {child: [{success: {}}]}}
