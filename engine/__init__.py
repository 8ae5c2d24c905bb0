"""The match engine: SoccerBots rules on pymunk. Never imports the language."""
