team: RIYTeam
description: >
  The paper's RIYTeam (Kaplan 2003), the first team with dynamic roles: the goalie is static;
  the robot closest to the ball attacks; of the rest, the one closest to our own goal defends;
  the other two support the attacker from behind. Each robot decides from its own sensing.
extends: base/paper-roles.yaml
assign:
  - goalie: {player: 0}
  - attacker: {closest: ball, hysteresis: 0.05}
  - defender: {closest: own_goal}
  - support: {rest: true}
