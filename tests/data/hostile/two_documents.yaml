# expect: 3: more than one YAML document
root: {idle: {duration_s: 1.0}}
---
root: {idle: {duration_s: 1.0}}
