defaults:
  team: market
  rules: {duration: 5}
scenarios:
  - name: no expectations
  - team: riy
    expect:
      - eventually: goals_for > 0
  - name: misspelt fields
    oponent: idle
    seeds: 0
    rate: 1.5
    side: north
    expect:
      - eventualy: goals_for > 0
      - eventually: goals_for > 0
        within: 99
      - always: goals_for > 0
        within: 2
      - at_end: true
        never: false
  - name: misspelt fields
    expect:
      - at_end: goals_for >= 0
