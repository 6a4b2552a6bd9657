duration: 1
#set sphere.mass=1e308
#set sphere.drag_coeff=1e308
