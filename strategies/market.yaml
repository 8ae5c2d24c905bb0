team: MarketTeam
description: >
  The paper's MarketTeam: every robot computes its own costs for scoring and for defending and
  broadcasts them; every robot runs the same auction on what it received, lowest cost wins. The
  ball owner sells the ball: it shoots itself, or passes to the teammate with the best bid.
extends: base/paper-roles.yaml
params:
  # weights of the paper's cost functions; the paper prints mu4 twice in C_ES: we read mu1
  mu1: {value: 1.0, range: [0, 5], doc: "C_ES: time to reach the ball"}
  mu2: {value: 0.5, range: [0, 5], doc: "C_ES: time to align ball and goal"}
  mu3: {value: 4.0, range: [0, 20], doc: "C_ES: per metre of blocked shooting lane"}
  mu4: {value: 1.0, range: [0, 5], doc: "C_bidder: time for the pass to arrive"}
  mu5: {value: 0.5, range: [0, 5], doc: "C_bidder: time for the owner to align the pass"}
  mu6: {value: 4.0, range: [0, 20], doc: "C_bidder: per metre of blocked passing lane"}
  mu7: {value: 1.0, range: [0, 5], doc: "C_defender: time to reach the defence point"}
  mu8: {value: 0.3, range: [0, 5], doc: "C_defender: time to face the defence point"}
  mu9: {value: 2.0, range: [0, 20], doc: "C_defender: per metre of blocked path to it"}
  lane: {value: 0.3, unit: m, doc: a lane narrower than this counts as blocked}
  pass_margin: {value: 1.0, range: [0, 10], doc: a pass must beat shooting by this much}
let:
  # the paper's clearances, as costs: how much of a lane of width `lane` is blocked
  blocked_goal: max(0, lane - clearance(opp_goal, opponents, start=ball))
  blocked_defence: max(0, lane - clearance(defence_point, others))
  c_es: mu1 * t_dist(push_point) + mu2 * t_align(ball, then=opp_goal) + mu3 * blocked_goal
  c_defend: mu7 * t_dist(defence_point) + mu8 * t_align(defence_point) + mu9 * blocked_defence
  # the auctioneer's view of each teammate's bid: C_bidder(i) = pass terms + C_ES(i)
  best_bid: min_of(teammates, mu4 * dist(it - ball) / kick_speed + mu5 * t_align(ball, then=it) + mu6 * max(0, lane - clearance(it, opponents, start=ball)) + it.c_es)
  receiver: lowest_of(teammates, mu4 * dist(it - ball) / kick_speed + mu5 * t_align(ball, then=it) + mu6 * max(0, lane - clearance(it, opponents, start=ball)) + it.c_es)
broadcast: [c_es, c_defend]
roles:
  attacker:
    doc: the ball owner; C_auctioneer = C_ES(me) against the best bid
    select:
      - when: c_es <= best_bid + pass_margin
        use: shoot
      - when: angle_between(ball, receiver - ball) < 0.5
        move: toward(behind(ball, receiver, push_depth))
        kick: can_kick and angle_between(ball, receiver - ball) < 0.25
      - move: 1.0 * toward(behind(ball, receiver, approach)) + 1.2 * swirl(ball, behind(ball, receiver, approach), sphere=0.25)
assign:
  - goalie: {player: 0}
  # with a teammate unheard (lost messages, a failed robot), fall back on what each robot senses
  - attacker: {lowest: c_es, hysteresis: 0.3, fallback: ball}
  - defender: {lowest: c_defend, hysteresis: 0.3, fallback: own_goal}
  - support: {rest: true}
