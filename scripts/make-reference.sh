#!/usr/bin/env bash
# Regenerate the LAMMPS reference outputs under reference/lammps/<case>/.
#
#   scripts/make-reference.sh                 # every case (pour_full takes minutes)
#   scripts/make-reference.sh CASE...         # only these cases
#   scripts/make-reference.sh --quick         # every case except pour_small, pour_full, make_pile, vib_small
#   scripts/make-reference.sh --no-run CASE.. # only rewrite SOURCE.md from existing outputs
#
# Each case folder holds its deck in.<case> and any data.* file it reads; these
# are the inputs and are never touched.  Everything else in the folder is an
# output and is deleted before the case is rerun (make_pile's pile.data too: it is
# an output, committed because vib_small and stress_frame read it).  Every case runs
# serially (one MPI rank, OMP_NUM_THREADS=1) with scripts/lmp (LAMMPS 22 Jul 2025).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
REF="$ROOT/reference/lammps"
LMP="$ROOT/scripts/lmp"
SUMMARY="$ROOT/scripts/reference-summary.py"

ALL_CASES=(
    collide_hooke_history collide_hooke collide_hertz_history
    collide_hertz_history_limit collide_periodic
    wall_drop_legacy wall_drop_legacy_spin wall_drop_modern wall_xplane
    pour_ranges pour_small pour_full
    vib_bead vib_bead_x vib_bead_shear make_pile vib_small stress_frame
    control_flow loop_amplitudes velocity_create create_random create_lattice
    deck_build deck_edit regions regions_move regions_cone atomfile msd_average ave_outputs chunk_shells create_subset set_values analysis readers
    temp_sphere viscous addforce setforce
)
SLOW_CASES=(pour_small pour_full make_pile vib_small)

die() { echo "make-reference: $*" >&2; exit 1; }

# ---------------------------------------------------------------- descriptions
# What each case checks; pasted at the top of its SOURCE.md.
describe() {
    case "$1" in
    collide_hooke_history|collide_hooke|collide_hertz_history|collide_hertz_history_limit)
        local law dt
        case "$1" in
        collide_hooke_history) dt=2e-4; law='`pair_style gran/hooke/history 5200 NULL 5.2 NULL 0.5 1` (Hooke normal spring, tangential spring with shear history; kt NULL = 2/7 kn, gamma_t NULL = gamma_n/2 and kept since dampflag = 1)' ;;
        collide_hooke) dt=2e-4; law='`pair_style gran/hooke 5200 NULL 5.2 NULL 0.5 1` (no shear history: the tangential force is the damping term only, capped by Coulomb; it reaches the cap only at the very start and end of the contact)' ;;
        collide_hertz_history) dt=5e-4; law='`pair_style gran/hertz/history 5200 NULL 60.0 NULL 0.5 1` (Hertzian: the whole Hooke force, normal and tangential, scaled by sqrt(overlap*R1*R2/(R1+R2)); gamma_n = 60 so that the damping makes the net normal force negative for the last 5 contact steps)' ;;
        collide_hertz_history_limit) dt=5e-4; law='`pair_style gran/hertz/history 5200 NULL 60.0 NULL 0.5 1 limit_damping` (as collide_hertz_history, but the net normal force is clamped at zero: in the last 5 contact steps Fn = 0 and so Ft = 0, where collide_hertz_history has Fn < 0)' ;;
        esac
        cat <<EOT
Two unequal spheres (type 1: d = 1.0, density 1.0, m = pi/6; type 2: d = 0.7, density 2.0,
m = 0.35918...) with initial velocities and spins (\`data.collide\`: x1 = 0, v1 = (0.5, 0, 0),
omega1 = (0, 0, 2.4); x2 = (0.81, 0.28, 0.1), v2 = (-0.5, 0, 0), omega2 = (0.5, 0, 2.4))
collide obliquely in a big fixed box (\`boundary f f f\`, -10..10, \`units si\`, no gravity,
\`comm_modify mode single vel yes\`, \`newton off\`, \`neighbor 0.2 bin\`, \`fix nve/sphere\`,
dt = $dt, 300 steps). Pair law: $law.
The spins make the contact slide (tangential force at the Coulomb cap, xmu = 0.5) for part
of the contact and stick for the rest; see the per-step pattern below.

Checks: pair forces and torques between unequal radii and masses (meff), the tangential
history update and its rescaling at the cap, torques with two different radii, and the
nve/sphere integration of x, v and omega.
\`dump.collide\`: every step 0..300, id type x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz,
sorted by id, %.17g. The forces in a row are the ones computed at that row's positions
(end of the step, before the second half-kick). Step 0 rows are the input state with the
setup forces (zero here: the spheres start apart).
Thermo every 10 steps: step atoms ke c_rot (erotate/sphere), \`norm no\`, %.17g.
EOT
        ;;
    collide_periodic)
        cat <<'EOT'
The same two spheres and law as collide_hooke_history (`gran/hooke/history 5200 NULL 5.2 NULL 0.5 1`,
dt = 2e-4, 300 steps) in a periodic box 6 x 6 x 6 (`boundary p p p`, -3..3). The pair has the
same relative position and velocity as in `data.collide`, shifted so that the contact is across
the x, y and z faces (`data.collide_periodic`: x1 = (2.6, 2.85, 2.97), x2 = (-2.59, -2.87, -2.93)),
plus a common drift vz = 2 for both, so atom 1 crosses the z face at step 76, in mid-contact
(its iz goes 0 -> 1). Contact steps and the slide/stick pattern equal collide_hooke_history's.

`neigh_modify delay 0 every 1 check no`: the lists are rebuilt every step, so every dumped
position is wrapped into the box. (With the default `check yes`, LAMMPS only remaps an atom into
the box at a rebuild: the dump then shows z > 3 for some steps. A test comparing positions
with a code that wraps every step must either use this deck or compare modulo the box.)

Checks: minimum-image contact geometry, ghost velocities/omegas across the boundary,
keeping the shear history when an atom is wrapped while in contact, and image flags.
`dump.collide`: every step, id type x y z ix iy iz vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz,
sorted by id, %.17g.
EOT
        ;;
    wall_drop_legacy|wall_drop_legacy_spin|wall_drop_modern)
        local wall extra
        case "$1" in
        wall_drop_modern) wall='`fix wall/gran hooke/history 5200 NULL 5.2 NULL 0.5 0 zplane 0.0 NULL` (LAMMPS 2025'"'"'s own hooke/history wall, whose tangential spring is scaled by sqrt(overlap*R): not the 2013 law)' ;;
        *) wall='`fix wall/gran granular hooke 5200 5.2 tangential linear_history 1485.7142857142858 0 0.5 damping mass_velocity zplane 0.0 NULL` (the 2013 law of `wall/gran 5200 NULL 5.2 NULL 0.5 0 zplane 0.0 2000.0`)' ;;
        esac
        case "$1" in
        wall_drop_legacy_spin) extra='The bead starts with v = (0.3, 0.1, 0) and omega = (6, -9, 1) rad/s, so the contact point slips at about 5.7 m/s at the first impact: most contacts slide at the Coulomb cap for part of the time and stick for the rest (pattern column). The tangential spring also reverses the slip, so vx, vy and omegax, omegay change sign from one bounce to the next; omegaz never changes (no twisting torque).' ;;
        wall_drop_modern) extra='Same start as wall_drop_legacy_spin (v = (0.3, 0.1, 0), omega = (6, -9, 1)). The normal motion is the same as in the legacy cases: z and vz in dump.bead are bit-identical in all three wall_drop cases (fz differs in its last bits in 21 of 3061 rows against wall_drop_legacy, 8 rows for wall_drop_legacy_spin), and a run of this deck without spin gives x, v, omega bit-identical to wall_drop_legacy. The tangential motion differs completely because of the sqrt(overlap*R) spring: compare the tables of this case and wall_drop_legacy_spin.' ;;
        *) extra='Pure vertical drop (no horizontal velocity, no spin): normal law only.' ;;
        esac
        cat <<EOT
One bead (d = 1, density 1, m = 0.5235987755982988) dropped from rest at z = 5 onto the floor
$wall,
gravity 1 along -z, \`units si\`, box -5..5 x -5..5 x -0.5..10 \`boundary p p f\`, \`atom_modify map array\`,
pair gran/hooke/history 5200 NULL 5.2 NULL 0.5 0 (defined, never active with one bead),
\`neighbor 0.2 bin\`, dt = 0.001, 40000 steps: 9 contacts.
$extra

Outputs: \`dump.bead\`: id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz (%.17g), written
every step while z < 0.75 (within 0.25 of touching; \`dump_modify skip\`) and every 100 steps
otherwise; fz includes gravity (-m). \`log.lammps\`: thermo every 100 steps (step atoms ke c_1 z vz, %.17g;
ke is 0 throughout because thermo_temp has 3N-3 = 0 degrees of freedom for one atom).
The key numbers list, for each contact (centre z < 0.5), the first and last step in contact
and the velocity on the last step out of contact before it ("before") and on the first step
out of contact after it ("after"). The "steps at Coulomb cap" count uses the wall force
f - m*g from the dump.
EOT
        ;;
    wall_xplane)
        cat <<'EOT'
Two beads (d = 1, density 1), each thrown (no gravity) at a side wall: bead 1 along -x at an
`xplane -4.0 NULL` wall, bead 2 along +y at a `yplane NULL 4.0` wall, both with a tangential
velocity component and spin, both walls in the legacy-equivalent form
`wall/gran granular hooke 5200 5.2 tangential linear_history 1485.7142857142858 0 0.5 damping mass_velocity`.
Box -10..10 fixed in x,y,z (`boundary f f f`), the beads far apart (no pair contact).
The xplane wall has only a lower plane, the yplane wall only an upper plane (NULL = none).
Bead 1: x = (-3.2, -5, 0), v = (-2, 0.5, 0.3), omega = (1, 5, -3.5); bead 2: x = (3, 3.2, 1),
v = (0.4, 2, -0.6), omega = (-4, 0.5, 3). Both touch their wall at steps 151..181; bead 1
slides at the Coulomb cap for most of it, bead 2 mostly sticks (pattern column).

Checks: wall normal along x and along y (sign of dx for a lower and an upper plane),
tangential history in the wall plane, torques. `dump.bead` every step, %.17g.
EOT
        ;;
    pour_ranges)
        cat <<'EOT'
`fix pour 500 1 4767548 diam range 0.8 1.2 vol 0.3 100 dens 0.9 1.1 region slab` into a small
periodic box (x, y -5..5 periodic, z -0.5..30 `fm`); slab = the whole x-y section (-5 5 -5 5) for
z 8.0..13.2 (above the final pile, whose top is near z = 6), gravity 1 along -z, legacy-equivalent
granular floor `zplane 0.0 NULL`, pair gran/hooke/history 5200 NULL 5.2 NULL 0.5 0,
`neighbor 0.2 bin`, `neigh_modify delay 0`, dt 0.001, 12000 steps.
The slab spans the periodic x and y width, so fix pour's overlap test needs minimum images.
LAMMPS plans 172 per event (volume counted with d_max = 1.2) every 3225 steps, "500 by step
6451", but random insertion fails before 172 twice (`Fewer insertions than requested`), so it
takes 4 events: 165, 157, 172, 6.

Checks: fix pour's schedule (the "Particle insertion:" line), its draw order with a radius
draw (range) and a density draw per particle, the per-event counts, the positions,
velocities, radii and masses of inserted atoms (bit for bit), and the early pile.
`dump.pour.gz`: every 100 steps, id type x y z vx vy vz radius mass, sorted by id, %.17g
(new atoms appear in the step-100 snapshot after each event: steps 1, 3226, 6451, 9676).
Thermo every 100 steps: step atoms f_ins ke c_1 (`norm no`, `dynamic/dof yes`, %.17g).
EOT
        ;;
    pour_small)
        cat <<'EOT'
The report's pour deck (Annexe C, deck 1) at reduced size: 2,000 beads in a 10 x 10 box
(region reg block -5 5 -5 5 -0.5 200; slab block -4.5 4.5 -4.5 4.5 150 199), every other line
as the report deck in modern syntax: gran/hooke/history 5200 NULL 5.2 NULL 0.5 0,
legacy-equivalent granular wall zplane 0.0 2000.0, neighbor 0.2 bin, neigh_modify delay 0,
timestep 0.001, fix pour seed 300719 diam one 1 vol 0.3 100 dens 1 1, comm_modify mode single vel yes,
compute_modify thermo_temp dynamic/dof yes, thermo 1000 (step atoms ke c_1), lost ignore norm no.
Run 60000 steps with the pour, unfix, then 50000 more (not shortened: the whole run takes under a minute).
The xyz dump of the deck is kept (nom_du_fichier.xyz.gz, every 10000 steps, %g); no restart.

Checks: the whole pour-and-settle pipeline at a size that runs in minutes; the final pile.
`final.dump.gz`: the last step, id type x y z vx vy vz radius sorted by id, %.17g.
Thermo format %.17g.
EOT
        ;;
    pour_full)
        cat <<'EOT'
The whole report pour deck (Annexe C, deck 1, 10,000 beads in a 20 x 20 box) in LAMMPS 2025
syntax: `comm_modify mode single vel yes`, the wall in the legacy-equivalent granular form
(`wall/gran granular hooke 5200 5.2 tangential linear_history 1485.7142857142858 0 0.5 damping mass_velocity zplane 0.0 2000.0`),
`diam one 1`, `region slab`, `compute_modify thermo_temp dynamic/dof yes`, restart into
./initialisation (created first). The xyz dump is written gzipped (nom_du_fichier.xyz.gz,
every 10000 steps, %g as LAMMPS writes it) and a full-precision final dump is added
(final.dump.gz: id type x y z vx vy vz radius, sorted, %.17g). Thermo format %.17g.

Checks: run time and memory of the real problem on one core, the final atom count and
energies, the schedule line. The max RSS below is that of the largest process of the run
(`/usr/bin/time -v` on scripts/lmp; the PyPI `lmp` is a Python launcher that starts the real
binary as a child; a 2-atom case shows about 30 MB, the launcher and the binary at rest).
The thermo line of step 60000 is printed twice (end of run 1, setup of run 2) and differs in
the last digits (relative 2e-16 to 4e-16), most likely because the setup of run 2 re-sorts or
re-lists the atoms and the sums are then taken in another order (pour_small's two lines agree). The restart initialisation/nom_du_fichier_depart.110000 is
written but git-ignored (10,000 beads).
EOT
        ;;
    vib_bead)
        cat <<'EOT'
One bead (d = 1, density 1, m = pi/6) on the report's vibrating floor: `fix wall/gran granular
hooke 5200 5.2 tangential linear_history 1485.7142857142858 0 0.5 damping mass_velocity zplane
0.0 2000.0 wiggle z 1 6.3`, the 2013 law of the report's `wall/gran 5200 NULL 5.2 NULL 0.5 0
zplane 0.0 2000.0 wiggle z 1 6.3`. The fix is defined at step 0, so the lower plane is at
z_w = 1 - cos(2 pi t/6.3) (0 at step 0, 2 at step 3150) and moves at v_w = (2 pi/6.3) sin(2 pi t/6.3)
(peak 0.9973); its peak acceleration (2 pi/6.3)^2 = 0.9947 is just below g = 1, so a bead resting on
it is never thrown, but a bouncing bead is kicked. `units si`, box -5..5 x -5..5 x -0.5..20
`boundary p p fm`, `atom_modify map array`, gravity 1 along -z, pair gran/hooke/history 5200 NULL
5.2 NULL 0.5 0 (defined, never active with one bead), `neighbor 0.2 bin`, `neigh_modify delay 0`,
dt = 0.001, 20000 steps (3.17 periods).

The bead starts at z = 0.6 (0.1 above the floor at its lowest), vz = 0, with v = (0.2, 0.1, 0) and
omega = (3, -2, 1). Started at z = 3 instead, it hops up to z = 12.7 and meets the floor only 3 times
(95 contact steps) in the 20000 steps; from z = 0.6 it bounces 35 times at all phases of the floor
(up and down, each contact 32 to 52 steps) and then rides the floor to the end (table below).

Checks: the moving wall (position and velocity, the relative normal velocity in the damping,
the wall velocity in the tangential slip), many contacts at different phases, a long contact
with an almost unloaded bead (at the floor's top the wall's normal force drops below 1e-3,
against m g = 0.52: see the key numbers).
Outputs: `dump.bead`: every 10 steps, id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz,
sorted, %.17g (fz includes gravity, -m); `dump.z.gz`: every step, id z vz fz, %.17g (for counting
the contact steps); thermo every 100 steps: step atoms ke c_1 z vz (`norm no`, %.17g; ke is 0
for one atom, as in wall_drop_legacy).
EOT
        ;;
    vib_bead_x|vib_bead_shear)
        local kw what
        case "$1" in
        vib_bead_x) kw='wiggle x 0.5 2.0'; what='The wiggle is along x, not along the wall normal: the plane stays at z = 0 and only its velocity oscillates, v_w = (A omega sin(omega t), 0, 0) with A = 0.5, omega = pi (peak 1.571). The bead slides at the Coulomb cap (|Ft| = mu m g = 0.2618) almost all the time, alternately pushed along +x and -x; it drifts a little in x and spins about y.' ;;
        vib_bead_shear) kw='shear y 0.3'; what='The plane stays at z = 0 and moves at v_w = (0, 0.3, 0). The bead slides for the first ~170 steps, then rolls: vy averages (2/7)*0.3, the rolling speed of a sphere dragged from rest by a belt, with an undamped oscillation of the tangential spring (gamma_t = 0) on top.' ;;
        esac
        cat <<EOT
One bead (d = 1, density 1, m = pi/6) resting on a floor that moves in its own plane:
\`fix wall/gran granular hooke 5200 5.2 tangential linear_history 1485.7142857142858 0 0.5 damping
mass_velocity zplane 0.0 2000.0 $kw\` (the 2013 wall law), gravity 1 along -z, \`units si\`, box
-5..5 x -5..5 x -0.5..20 \`boundary p p fm\`, pair gran/hooke/history 5200 NULL 5.2 NULL 0.5 0 (never
active), \`neighbor 0.2 bin\`, dt = 0.001, 10000 steps. The bead starts at rest (v = 0, omega = 0)
at z = 0.49989930792776954 = 0.5 - (pi/6)/5200, the static overlap, and never leaves the floor.
$what

Checks: the wall velocity in the tangential slip without any wall motion, the tangential
history and the Coulomb cap under a constant normal load, the friction torque.
\`dump.bead\`: every 10 steps, id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz, sorted,
%.17g (fz includes gravity). Thermo every 100 steps: step atoms ke c_1 x y z (%.17g).
EOT
        ;;
    make_pile)
        cat <<'EOT'
The settled 2,000-bead pile that vib_small and stress_frame read (`read_data
../make_pile/pile.data`). The deck is pour_small's (reference/lammps/pour_small/in.pour_small:
the report's pour deck at reduced size, 60000 steps of pour, 50000 of settling) without its two
dumps, plus `write_data pile.data` at the end. The pile is the same as pour_small's final state
(compared below with ../pour_small/final.dump.gz).

`pile.data` (write_data defaults): header with the box (-5..5, -5..5, -0.5..200: z-high is the
shrink-wrap minimum of `fm`), `Atoms # sphere` (id type diameter density x y z ix iy iz) and
`Velocities` (id vx vy vz omegax omegay omegaz), rows in memory order, floats written in the
shortest form that reads back to the same double; no Pair Coeffs for gran pair styles. The data
file holds no pair or wall shear history (a restart would), so the cases that read it start
with all tangential springs at zero. The header says `timestep = 110000`, but read_data leaves
the timestep at 0. The file is an output of this case but committed, because the other two
cases read it; rerunning make_pile reproduces it byte for byte.
EOT
        ;;
    vib_small)
        cat <<'EOT'
The report's vibration deck (Annexe C, deck 2, reference/decks/report/in.vibrate) in LAMMPS 2025
syntax, on the 2,000-bead pile of ../make_pile/pile.data (10 x 10 box, `boundary p p fm`) instead
of the 10,000-bead restart, for 20 periods (126000 steps) instead of 3000:
`read_data ../make_pile/pile.data` (after units si, atom_style sphere, boundary p p fm, newton
off, comm_modify mode single vel yes), `neighbor 0.2 bin` and `neigh_modify delay 0` (as in the
pour; see lammps-traps.md), then the deck's own lines: gran/hooke/history 5200 NULL 5.2 NULL 0.5 0,
timestep 0.001, reset_timestep 0, nve/sphere, gravity 1, `fix zlower all wall/gran granular hooke
5200 5.2 tangential linear_history 1485.7142857142858 0 0.5 damping mass_velocity zplane 0.0 2000.0
wiggle z 1 6.3`, compute 1 erotate/sphere, thermo_style custom step atoms ke c_1, `thermo_modify
lost ignore norm no`, `compute_modify thermo_temp dynamic/dof yes`, `compute spa all stress/atom
NULL virial`, `compute dqm all displace/atom` (both unused, as in the report deck), `dump id all
custom 6300 dump_vib_*.gz id type x y z vx vy vz`. Changed: thermo every 630 steps (not 6300)
with %.17g; the dumps are written here (not ./dump/), sorted by id, %.17g; no xyz dump.
Unlike the report's restart, the data file holds no shear history: all tangential springs
start at zero.

Checks: the whole vibration pipeline (read_data, a pile on the moving floor, per-period gzipped
dumps named by step) on a problem that runs in a minute. At every multiple of 6300 steps the
floor is back at z = 0 and at rest, which is where the dumps are taken. The pile follows the
floor but rings on it: ke swings between near 0 (floor at rest) and up to 1.6 times
1/2 M v_w^2 within each period.
EOT
        ;;
    stress_frame)
        cat <<'EOT'
Per-atom stress and displacement of the settled pile (`read_data ../make_pile/pile.data`, 2,000
beads, 10 x 10 box, `boundary p p fm`) on a static floor: the vib_small settings without the
wiggle (`wall/gran granular hooke 5200 5.2 tangential linear_history 1485.7142857142858 0 0.5
damping mass_velocity zplane 0.0 2000.0`, gran/hooke/history 5200 NULL 5.2 NULL 0.5 0, gravity 1,
neighbor 0.2 bin, dt 0.001), with `compute spa all stress/atom NULL virial` (the report's
`stress/atom virial`; the 2013 spelling is an error in LAMMPS 2025), `compute spafull all
stress/atom NULL` (with the kinetic term) and `compute dqm all displace/atom`, 200 steps.
`dump.stress.gz`: steps 0 and 200, id x y z c_spa[1..6] c_spafull[1..6] c_dqm[1..4], sorted,
%.17g (components xx yy zz xy xz yz; stress times volume in N m, compression negative; the
wall and gravity add nothing).

At step 0 the forces are those of the setup: the data file holds no shear history and
dampflag = 0, so every contact force is normal, k_n delta - m_eff gamma_n v_n (the key numbers
recompute c_spa from pile.data this way). In 200 steps the tangential springs are built up
again, so step 200 has the stress of contacts with tangential history. The displacements are
measured from the positions read (the compute is defined at step 0).
Thermo every 10 steps: step atoms ke c_1 (%.17g).
EOT
        ;;
    control_flow)
        cat <<'EOT'
Issue 8, point 1: the LAMMPS input language of a campaign deck, with no dynamics. Every line
the deck prints goes to `prints.txt` (`print ... append prints.txt screen no`), which the test
compares with sable's byte for byte. Covered: `loop` with `pad`, `index` over words, nested
loops ended by `next` (which skips the next `jump`), `jump SELF label` backward and forward,
`if` / `elif` / `else` with numbers, words, `&& || |^ !` and parentheses, `file` (data.values:
comments, blank lines, a line of two words), `format`, `getenv` (the run sets
SABLE_CONTROL_FLOW_TEST=hello), `world`, `universe` and `uloop` stepped together by one `next`,
a `string` redefined with an immediate inside, immediate `$(...)` with and without formats,
math functions and constants, the group and region functions (count, mass, xcm, vcm, bound,
gyration, ke, angmom, inertia, omega) on three atoms made with `create_atoms single` and `set`,
atom values `x[2]` (with `atom_modify map array`, which LAMMPS needs for them), `clear` keeping
the variables, `variable delete` of a variable that is gone, a command name held in a
variable. The first line, `shell rm prints.txt`, warns when there is nothing to remove.
EOT
        ;;
    loop_amplitudes)
        cat <<'EOT'
Issue 8, point 4: a campaign deck that loops over three floor amplitudes (A = 0.5, 1.0, 1.5)
with `variable A index`, `label`, `clear`, `next A` and `jump SELF`. Each pass is vib_small's
deck on the 2,000-bead pile of ../make_pile/pile.data (`wall/gran granular hooke ... zplane 0.0
2000.0 wiggle z ${A} 6.3`, gran/hooke/history 5200 NULL 5.2 NULL 0.5 0, gravity 1, nve/sphere,
dt 0.001) for 1260 steps (a fifth of a period), and writes its own dump set
`dump_A${A}_*.gz` every 315 steps (id x y z vx vy vz, sorted, %.17g), then prints ke, the
highest bead (`bound(all,zmax)`) and the step. The same three passes written out one by one
are tests/decks/loop_amplitudes/in.A*.
EOT
        ;;
    velocity_create)
        cat <<'EOT'
Issue 8, point 2: the `velocity` command on the 2,000-bead pile of ../make_pile/pile.data (IDs
1..2000, per-atom masses), `units lj`: `create` with `loop all` (the default: one draw triplet
per atom ID), `loop geom` (the generator reset from each position) and `loop local` (100
warm-up draws), `dist uniform` and `gaussian`, `mom yes/no`, `rot yes`, `sum yes`, `temp ID` of
another group; then `scale`, `ramp` (with `sum yes`, `units box`), `zero angular` and `zero
linear`. `dump.N_*`: the velocities after each step (write_dump, id vx vy vz, sorted, %.17g);
`prints.txt`: the temperature 2 ke / (3N - 3) after each (LAMMPS refuses the thermo keyword temp
and computes in formulas before a run), and the centre-of-mass velocity and the angular momentum
of group low at the end (zero to round-off). The test compares both byte for byte.
EOT
        ;;
    create_random)
        cat <<'EOT'
Issue 8, point 2: `create_atoms random` filling a box 10 x 10 x 20 (periodic in x and y, units
si) four times: 300 atoms anywhere (no overlap test), 200 in a bottom slab 1.0 apart (`units
box`, `maxtry 50`), 150 in a cylinder 0.9 apart (`maxtry 20`; `units lattice` with lattice none
1: the same), 100 outside a cylinder (`side out`: the region's bounding box is not used) 1.0
apart with the default maxtry (1000 in LAMMPS's code; its doc page says 10). The slab and the
cylinder fill up: LAMMPS warns that it inserted 194 of 200 and 139 of 150. `dump.atoms`: every
atom (id type x y z, sorted, %.17g); the test compares it byte for byte.
EOT
        ;;
    create_lattice)
        cat <<'EOT'
Issue 8, point 2: `lattice` and `create_atoms box/region`, five cases separated by `clear`:
fcc in lj units (scale = reduced density 0.8) filling a periodic box of 4 x 4 x 4 cells with two
basis atoms of type 2; hcp in si units (a = 1.1) with `origin` and `orient x 1 1 0 orient y -1 1
0` inside a cylinder region of a fixed box; sc with `spacing 1.2 1.0 1.5` in a block region
`side out` (periodic x and y); `custom` with a1 a2 a3 and two basis atoms (lj density 0.6);
bcc then diamond (with origin) into two slabs of one box. One dump per case (id type x y z,
sorted, %.17g) and the spacings (`xlat ylat zlat`) in prints.txt; the test compares them byte
for byte.
EOT
        ;;
    deck_build)
        cat <<'EOT'
Issue 8, point 2: building a pile as a deck from the LAMMPS world does, in a box periodic in x
and y, fixed in z (units si): 720 beads on an fcc lattice (a = 1.6); `displace_atoms random 0.3
0.3 0.2` (the generator reset from each position) and `move 0.75 -0.4 0` (remapped into the
periodic box); `delete_atoms overlap 1.0 all all` (LAMMPS first loses the beads the random
shake put below z = 0, then deletes in atom order over a full list, with the tag rule across
periodic sides; 524 deleted); `delete_atoms region` (a vertical cylinder); `delete_atoms group
... compress no`; `set type/fraction 2 0.3` (the generator reset from each position), then
diameters and densities by type. The deck needs a pair style for delete_atoms overlap in
LAMMPS (its neighbor list) and `comm_modify vel yes` for that pair style. A dump after each
stage (id type x y z ix iy iz, the last with diameter and mass, sorted, %.17g); the test
compares them byte for byte.
EOT
        ;;
    deck_edit)
        cat <<'EOT'
Issue 8, point 2 (the rest of displace_atoms and delete_atoms): 960 beads on an sc lattice in a
box periodic in x and y, fixed in z; `displace_atoms ramp` (two, box and lattice units),
`rotate` about a vertical axis and about a tilted one (unwrapped positions, remapped into the
periodic box with image flags), `move` by an equal-style and an atom-style variable; then
`delete_atoms random fraction 0.2 no` in a region, `fraction 0.35 yes` in a group (`compress
no`), `count 57 no`, `variable` (an atom-style Boolean) and `fraction 0.5 no` in a sphere (the
modern form of the 2013 `porosity`, which LAMMPS 2025 refuses; tests/control_flow.rs also runs
the deck with the 2013 line on sable). A dump per stage (id type x y z ix iy iz, sorted, %.17g)
and the atom counts in prints.txt; the test compares them byte for byte.
EOT
        ;;
    regions)
        cat <<'EOT'
Issue 8, point 2: the region styles sphere, plane, union and intersect (side in and out, units
lattice and box) as a granular deck uses them: `create_atoms region` on an sc lattice in the
intersection of a sphere and a half-space and in a spherical shell (a sphere intersected with
the outside of a smaller one); `create_atoms random` in a sphere (its bounding box) and in the
outside of a union (no bounding box) with overlap; `group region`, `set region`, `delete_atoms
region`; count(all,REGION) in formulas. A dump per stage (id type x y z, sorted, %.17g) and the
counts in prints.txt; the test compares them byte for byte.
EOT
        ;;
    regions_move)
        cat <<'EOT'
Issue 8, point 2: region prism (tilts, INF bounds, side out, lattice and box units) and moving
regions (`move` with NULL components, `rotate` about a point and axis, both, a rotated
cylinder) driven by equal-style variables that change between commands, in create_atoms
(lattice, and random in the prism's bounding box and in a moving region), group, set,
delete_atoms and count(). A dump per stage (id type x y z, sorted, %.17g) and the counts in
prints.txt; tests/control_flow.rs compares them byte for byte.
EOT
        ;;
    regions_cone)
        cat <<'EOT'
Issue 8, point 2: the region styles cone and ellipsoid: a hopper-like cone along z (box units),
a cone along x in lattice units, a cone from EDGE to EDGE, a cone side out, an ellipsoid in
box units and one in lattice units, in create_atoms region and random (the regions' bounding
boxes, overlap), group region, set region, delete_atoms region and count(); and a cone written
`EDGE 6` whose hi LAMMPS 2025 reads as the box edge (its code tests lo's word for EDGE; sable
reads it the same way and warns). A dump per stage (id type x y z, sorted, %.17g) and the counts
in prints.txt; tests/control_flow.rs compares them byte for byte.
EOT
        ;;
    atomfile)
        cat <<'EOT'
Issue 8, point 1 (variable atomfile): 72 atoms on an sc lattice; the deck writes its own file of
per-atom values (three sets, comments, a blank line between sets), reads it with `variable a
atomfile`, and reads it through `v_a[ID]`, an atom-style formula on it, dumps and `compute reduce
sum`; `next a` reads the next set; after `delete_atoms group ... compress yes` the values follow
the renumbered atoms; a `label`/`next`/`jump` loop ends when the sets are exhausted. Dumps (id x
and the values, sorted, %.17g) and prints.txt; tests/control_flow.rs compares them byte for byte.
EOT
        ;;
    msd_average)
        cat <<'EOT'
Issue 8, point 3 (compute msd average yes): three beads at constant speeds crossing periodic
sides; compute msd average yes, alone and with com yes, next to the plain msd, read by thermo
(every 3 steps), fix ave/time (every step: dump.avt) and fix print (every 4 steps: prints.txt),
over two runs. LAMMPS moves the running-average reference once per reader of a step and again
at each run's set-up, so the values depend on who reads them when; sable does the same. The
test compares dump.avt and prints.txt byte for byte (%.17g).
EOT
        ;;
    ave_outputs)
        cat <<'EOT'
Issue 8, point 3 (output keywords of fix ave/time and fix ave/chunk): two beads at constant
speeds; fix ave/time `off` under `ave running` and `ave window 2` (LAMMPS's running window
total: add the new output, subtract the oldest), `overwrite`, `append` to a file a print
started and a fix ave/chunk appends to as well (headers in the order LAMMPS writes them);
fix ave/chunk `ave running overwrite`. Every dump.* file and prints.txt byte for byte.
EOT
        ;;
    chunk_shells)
        cat <<'EOT'
Issue 8, point 3 (chunk/atom bin/sphere and bin/cylinder): 3,240 beads on an sc lattice, random
velocities; spherical shells (box and lattice units; pbc yes with discard yes) and cylindrical
shells times layers along the axis (z in box units; x in lattice units, where LAMMPS scales the
axis bins but not the axis position and radii; y from the centre with pbc yes and discard yes),
read by fix ave/chunk with density/number, density/mass and velocities. The test compares the
six files byte for byte.
EOT
        ;;
    create_subset)
        cat <<'EOT'
Issue 8, point 2 (create_atoms subset, ratio, var, set): an fcc lattice (a = 1.5) in a box
periodic in x and y; `create_atoms box subset 300 SEED` (LAMMPS's RanMars select_subset over
the sites in loop order), `create_atoms region ratio 0.4 SEED basis 2 3` on the top slab, and
`create_atoms region var V set x X set z Z` (internal variables set to each site, an
equal-style test of a sine-shaped surface). A dump per stage (id type x y z, sorted, %.17g) and
the count in prints.txt; the test compares them byte for byte.
EOT
        ;;
    set_values)
        cat <<'EOT'
Issue 8, point 2 (set with atom-style variables, type/ratio, type/subset): 120 beads on an sc
lattice; `set group all diameter v_d density v_rho` (random() in an atom-style variable:
polydisperse beads; density by height), `omega v_w 0 v_w`, `vz v_w`, `type v_t`, then
`type/ratio 3 0.25 SEED` and `type/subset 3 7 SEED` (LAMMPS's RanMars select_subset in atom
order). One dump (id type x y z diameter mass omegax omegaz vz, sorted, %.17g) and prints.txt;
the test compares them byte for byte.
EOT
        ;;
    analysis)
        cat <<'EOT'
Issue 8, point 3: what the team's decks compute and print, on the 2,000-bead pile of
../make_pile/pile.data on the wiggling floor (A = 1.0, T = 6.3, 1260 steps). Computes msd (all,
`com yes`, the group of the beads below z = 3), com, reduce (max, ave, sumabs, and ave of an
ave/atom column), property/atom (id radius xu zu vz, dumped as `c_prop[*]`), contact/atom (all,
and with a second group), coord/atom (cutoff 1.0; cutoff 0.98 in the low group), chunk/atom
bin/1d (`z lower 1.0`, and `z center 2.0` with `bound z 1.0 12.0`); fixes ave/chunk (norm all,
ave one: density/number vz temp c_cont c_prop[5]; norm sample, ave running, format: density/mass
c_coord), ave/time (mode scalar with a variable; mode vector), print (formulas reading computes),
ave/atom (vz and c_cont) read by the dump and by compute reduce; thermo reading them all.
bin/2d (x, z) and bin/3d (z, y, x, with a bound and discard yes) chunks in ave/chunk. Outputs:
layers.txt, slabs.txt, map.txt, bricks.txt, avt.txt, avv.txt, print.txt, dump_<step>.gz (every 315 steps,
sorted, %.17g), the thermo lines in log.lammps (%.17g).
EOT
        ;;
    readers)
        cat <<'EOT'
Every path a result is read through, on the quantities a run computes only when something reads
them (issue 17, point 1). The settled pile of `../make_pile/pile.data` (2,000 beads, `boundary p p
fm`) on a floor wiggling along x (`wall/gran granular hooke 5200 5.2 tangential linear_history
1485.7142857142858 0 0.5 damping mass_velocity zplane 0.0 2000.0 wiggle x 0.2 0.5`), gran/hooke/history
5200 NULL 5.2 NULL 0.5 0, gravity 1, dt 0.001, 600 steps, integrated by `fix nve`: nothing
integrates rotation, so the torques are needed only because the deck reads them. Thermo has no
`press` column.
- torques through `compute property/atom tqx tqy tqz`: dumped (`c_tq[*]`), summed by `compute
  reduce sum` (three inputs) and `sumabs` (one input) for thermo and fix print;
- the per-atom virial of `compute stress/atom NULL virial` through `compute reduce sum`, an
  equal-style variable P = -(sum of the diagonal)/(3 V), `fix ave/atom 10 5 100 c_s[3]` (dumped),
  `fix ave/time 10 5 100 c_thermo_press v_P` (avt.txt) and `fix print 50` (print.txt: every 50
  steps, so half of its lines fall between thermo steps);
- the pair virial through `compute pressure` (`c_thermo_press`) in a variable in thermo, in fix
  ave/time and in fix print.
`dump.readers.gz` every 200 steps: id x y z fx fy fz c_tq[1..3] c_s[3] f_avs, sorted, %.17g.
LAMMPS 22 Jul 2025 refuses the thermo keyword `press` in a variable when thermo does not print
it, hence `c_thermo_press`; and gives wrong values for `compute reduce sumabs` and `aveabs` with
several inputs (sumabs: values near 1e-319; aveabs: the sum), hence `sum` for three inputs.
EOT
        ;;
    temp_sphere|viscous|addforce|setforce)
        cat <<'EOT'
27 beads (`data.beads`: d = 1.0 / 0.8 / 0.9 and density 1 / 1 / 2 for types 1 / 2 / 3, the type
cycling with the id) on a 3 x 3 x 3 grid of spacing 1.1 jittered by +-0.04, in a periodic box 3.3
on a side (`boundary p p p`, -1.65..1.65), random velocities (+-1 per component) and spins (+-3 or
+-4), `units si`, `newton off`, `comm_modify mode single vel yes`, `neighbor 0.2 bin`, `neigh_modify
delay 0`, `pair_style gran/hooke/history 5200 NULL 5.2 NULL 0.5 1`, `fix nve/sphere`, dt = 5e-4.
The beads collide a few at a time. Thermo `norm no` unless said, %.17g; dumps sorted by id, %.17g.
The notes on the style (hook, order, outputs, rounding) are in ../../new-styles-notes.md.
EOT
        case "$1" in
        temp_sphere) cat <<'EOT'

`compute temp/sphere` (dof all: 6 per bead minus extra/dof 3), `temp/sphere dof rotate` (3 per
bead; dof rotate sets extra/dof to 0), a group's temp/sphere (type 2) with `compute_modify
extra/dof 0`, plain `compute temp` (3 per bead minus 3) and erotate/sphere, 1000 steps; then
`delete_atoms` of ids 1 2 3 (compress yes: the ids become 1..24), `compute_modify Trot extra/dof
3` and 200 steps more: the degrees of freedom are counted again at the run's setup.
`thermo_modify temp T` makes thermo's temp the temp/sphere compute, and ke = T * (dof/2) kB, i.e.
the translational plus rotational kinetic energy, and press's kinetic term dof kB T / (3V) too.
Thermo every 10 steps: step atoms temp ke etotal press c_T c_Trot c_Tp c_Ts c_rot c_T[1..6]
c_Trot[1] c_Trot[4]. `dump.beads` every 100 steps: id type radius mass x y z vx vy vz omegax
omegay omegaz (step 1000 only once, with 27 atoms: the second run does not dump its first step
again). Units si: kB = 1.3806504e-23, so temperatures are ~1e22.
EOT
            ;;
        viscous) cat <<'EOT'

`fix 3 damped viscous 2.0 scale 1 0.5 scale 2 7.0 scale 2 3.0` on the group `damped` (ids 4..27;
ids 1..3 are `free`): gamma = 1.0, 6.0, 2.0 for types 1, 2, 3 (the second `scale 2` replaces the
first: factors multiply gamma, not each other), after `fix 2 all gravity 1.0 vector 0 0 -1`, 2000
steps. The beads fall through the periodic z and approach their terminal speeds m g / gamma.
Thermo every 10 steps: step atoms ke c_rot. `dump.viscous` every 100 steps: id type mass x y z vx
vy vz fx fy fz (f after all fixes: pair + gravity - gamma v, where v is the half-step velocity
the fix saw, not the dumped one).
EOT
            ;;
        addforce) cat <<'EOT'

Three fixes on the three types: `fix push A addforce 0.3 0.0 -0.2` with `fix_modify push energy
yes` (so pe = f_push), `fix wave B addforce v_fx 0.05 0.0` with `variable fx equal
0.1*sin(step*0.01)`, and `fix kick C addforce 0.0 0.1 0.0 every 3` (added on steps divisible by 3
only; in between, f_kick and f_kick[1..3] keep the values of the last step it acted on), 1000
steps; then `thermo_modify norm yes` and 100 steps more (scalar and vector are extensive: divided
by the 27 atoms; v_fx is not). Thermo every 10 steps: step atoms ke pe f_push f_push[1..3] f_wave
f_wave[1..3] f_kick f_kick[1..3] v_fx. `dump.addforce` every 50 steps: id type x y z ix iy iz vx vy
vz fx fy fz.
EOT
            ;;
        setforce) cat <<'EOT'

`fix freeze freeze setforce 0.0 0.0 0.0` on ids 5 14 23 (type 2, a column at x = y = 0 through
the periodic z, started at rest: they never move, but spin), `fix hold hold setforce 0.0 NULL
v_fz` on the other type-2 beads with `variable fz equal -0.3*cos(step*0.02)`, between `fix 2 all
gravity 1.0 vector 0 0 -1` (defined before: f_freeze and f_hold include the weight) and `fix visc
all viscous 1.0` (defined after: it adds -gamma v to the forces that setforce set), 1000 steps.
Thermo every 10 steps: step atoms ke f_freeze[1..3] f_hold[1..3] v_fz. `dump.setforce` every 50
steps: id type mass x y z vx vy vz fx fy fz omegax omegay omegaz.
EOT
            ;;
        esac
        ;;
    *) die "no description for $1" ;;
    esac
}

# ---------------------------------------------------------------- running
is_slow() { local c; for c in "${SLOW_CASES[@]}"; do [[ $c == "$1" ]] && return 0; done; return 1; }

# A file written by another case that this case reads (that case must be run first;
# it comes earlier in ALL_CASES).
needs_file() {
    case "$1" in
    vib_small|stress_frame|loop_amplitudes|velocity_create|analysis|readers) echo make_pile/pile.data ;;
    esac
}

run_case() {
    local c="$1" dir="$REF/$1" need
    need="$(needs_file "$c")"
    [[ -f "$dir/in.$c" ]] || die "missing deck $dir/in.$c"
    [[ -z "$need" || -f "$REF/$need" ]] || die "$c reads reference/lammps/$need: run that case first"
    # delete previous outputs (everything but the deck, data files, .gitignore)
    find "$dir" -mindepth 1 -maxdepth 1 ! -name "in.$c" ! -name 'data.*' ! -name .gitignore \
        -exec rm -rf {} +
    case "$c" in
    pour_full) mkdir -p "$dir/initialisation" ;;
    esac
    echo "make-reference: running $c" >&2
    local started rc=0
    started="$(date -u '+%Y-%m-%d %H:%M:%S UTC')"
    (
        cd "$dir"
        # control_flow prints this variable through a getenv-style variable
        SABLE_CONTROL_FLOW_TEST=hello OMP_NUM_THREADS=1 /usr/bin/time -v -o time-v.txt \
            "$LMP" -in "in.$c" -log log.lammps -screen none
    ) || rc=$?
    {
        echo "date: $started"
        echo "command: cd reference/lammps/$c && SABLE_CONTROL_FLOW_TEST=hello OMP_NUM_THREADS=1 ../../../scripts/lmp -in in.$c -log log.lammps -screen none"
        echo "timed with: /usr/bin/time -v -o time-v.txt (output kept in time-v.txt)"
        echo "host: $(nproc) cores, $(uname -sr)"
    } > "$dir/run-info.txt"
    if (( rc != 0 )) || grep -q '^ERROR' "$dir/log.lammps"; then
        grep -m5 'ERROR' "$dir/log.lammps" >&2 || true
        die "$c failed (rc=$rc)"
    fi
}

write_source() {
    local c="$1" dir="$REF/$1"
    [[ -f "$dir/log.lammps" ]] || die "$c has no log.lammps; run it first"
    local version elapsed rss warnings
    version="$(grep -m1 '^LAMMPS (' "$dir/log.lammps" || echo '?')"
    elapsed="$(sed -n 's/^[[:space:]]*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$dir/time-v.txt")"
    rss="$(sed -n 's/^[[:space:]]*Maximum resident set size (kbytes): //p' "$dir/time-v.txt")"
    warnings="$(grep -h 'WARNING' "$dir/log.lammps" | sed 's/^/    /' | sort | uniq -c || true)"
    {
        echo "# Reference case \`$c\`"
        echo
        describe "$c"
        echo
        echo "## Run"
        echo
        echo "- LAMMPS version (from log.lammps): \`$version\`"
        echo "- $(sed -n 's/^date: /date: /p' "$dir/run-info.txt")"
        echo "- command (from the repo top): \`$(sed -n 's/^command: //p' "$dir/run-info.txt")\`"
        echo "- regenerate with: \`scripts/make-reference.sh $c\`"
        echo "- wall time (elapsed): $elapsed; max RSS: $rss kB; $(sed -n 's/^host: //p' "$dir/run-info.txt"), 1 MPI rank, 1 thread"
        echo
        echo "## Warnings in log.lammps"
        echo
        if [[ -n "$warnings" ]]; then
            echo '```'
            echo "$warnings"
            echo '```'
        else
            echo "None."
        fi
        echo
        echo "## Key numbers"
        echo
        "$ROOT/V/bin/python3" "$SUMMARY" "$c" "$dir"
        echo
        echo "## Files"
        echo
        (cd "$dir" && find . -type f ! -path './initialisation/*' | sort | sed 's|^\./||' | while read -r f; do
            echo "- \`$f\` ($(stat -c %s "$f") bytes)"; done)
        if [[ -d "$dir/initialisation" ]]; then
            (cd "$dir" && find initialisation -type f | sort | while read -r f; do
                echo "- \`$f\` ($(stat -c %s "$f") bytes, git-ignored, not committed)"; done)
        fi
    } > "$dir/SOURCE.md"
}

main() {
    local norun=0 quick=0 cases=() c
    while (( $# )); do
        case "$1" in
        --no-run) norun=1 ;;
        --quick) quick=1 ;;
        -h|--help) sed -n '2,12p' "${BASH_SOURCE[0]}"; exit 0 ;;
        -*) die "unknown option $1" ;;
        *) cases+=("$1") ;;
        esac
        shift
    done
    if (( ${#cases[@]} == 0 )); then
        for c in "${ALL_CASES[@]}"; do
            if (( quick )) && is_slow "$c"; then continue; fi
            cases+=("$c")
        done
    fi
    (( norun )) || "$ROOT/scripts/install-lammps.sh" >/dev/null
    for c in "${cases[@]}"; do
        (( norun )) || run_case "$c"
        write_source "$c"
        echo "make-reference: $c done -> reference/lammps/$c/SOURCE.md" >&2
    done
}

# main is called on the last line so that bash has parsed the whole file
# before running (editing the script during a long run is then harmless).
main "$@"; exit
