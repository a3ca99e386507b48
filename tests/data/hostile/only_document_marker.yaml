# expect: 1: not a mapping
---
