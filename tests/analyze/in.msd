# a few hundred beads on a vibrated floor, for sable analyze msd against compute msd
units lj
atom_style sphere
boundary p p fm
newton off
comm_modify mode single vel yes
region reg block 0 6 0 6 0 40 units box
create_box 1 reg
create_atoms 1 random 300 12345 NULL overlap 1.0 maxtry 200
set type 1 diameter 1.0
set type 1 density 1.0
velocity all create 2.0 4928 loop geom
pair_style gran/hooke/history 5200 NULL 5.2 NULL 0.5 0
pair_coeff * *
neighbor 0.2 bin
neigh_modify delay 0
timestep 0.001
fix 1 all nve/sphere
fix 2 all gravity 1 vector 0 0 -1
fix zlower all wall/gran granular hooke 5200 5.2 tangential linear_history 1485.7142857142858 0 0.5 damping mass_velocity zplane 0.0 2000.0 wiggle z 1 0.5
compute msd all msd
fix m all ave/time 100 1 100 c_msd[1] c_msd[2] c_msd[3] c_msd[4] file msd.txt format " %.16g"
dump d all custom 100 dump.msd id type x y z ix iy iz
dump_modify d format float %.17g
thermo 500
run 3000
