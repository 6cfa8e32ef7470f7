# fix move rotate / wiggle with NULL (3d, periodic) -- no pair style
units si
atom_style sph
atom_modify map array
boundary p p p
region box block 0 10 0 10 0 10 units box
create_box 1 box
create_atoms 1 single 2 3 1 units box
create_atoms 1 single 9.5 4 5 units box
mass 1 2
group r id 1
group w id 2
fix mr r move rotate 5 5 0 0 0 1 4.0 units box
fix mw w move wiggle 1.0 NULL 0.0 3.0 units box
fix af w addforce 0.0 1.0 0.0
timestep 0.1
run 7
print "R $(x[1]:%.17g) $(y[1]:%.17g) $(z[1]:%.17g) $(vx[1]:%.17g) $(vy[1]:%.17g) $(vz[1]:%.17g)"
print "W $(x[2]:%.17g) $(y[2]:%.17g) $(z[2]:%.17g) $(vx[2]:%.17g) $(vy[2]:%.17g) $(vz[2]:%.17g)"
