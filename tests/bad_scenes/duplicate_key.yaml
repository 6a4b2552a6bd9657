# expect: :4: duration: duplicate key (first at line 2)
duration: 5
dt: 0.001
duration: 6
