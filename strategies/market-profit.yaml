team: MarketProfit
description: >
  MarketTeam with team-profit assignment (the paper's Fig. 2) instead of greedy auctions: the
  attacker and defender roles go together to the two robots whose costs add up to the least.
extends: market.yaml
assign:
  - goalie: {player: 0}
  - optimal: {attacker: c_es, defender: c_defend}
  - support: {rest: true}
