name: ~
duration:
dt: ~
robot:
leader: ~
followers: null
control: {dynamic: {type: ~}}
