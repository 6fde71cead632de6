# expect: expected a mapping at the top level
- [1, 2]
