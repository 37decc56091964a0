# Validation tasks 1-3 (paper Sect. 3.3): 1 collision, 2 two predators at once, 3 immobilized by three.
name: validation
team_type: null
task_id: 1
options: {}
