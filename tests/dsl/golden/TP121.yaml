extends: base.yaml
team: Example
remove: [suport]
