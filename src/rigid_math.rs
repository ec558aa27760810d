//! The rigid-body arithmetic of LAMMPS (`src/math_extra.h`, `src/math_extra.cpp`,
//! `src/math_eigen_impl.h`), written operation for operation in the same order so that sable's
//! rigid bodies follow LAMMPS's to the bit: quaternions (scalar first, `[w, i, j, k]`), principal
//! axes `ex, ey, ez` (the columns of the rotation matrix), the Jacobi diagonalisation of an
//! inertia tensor (`MathEigen::jacobi3`), and the Richardson update of a body's orientation.
//! Read from LAMMPS's sources, not copied.

/// A 3-vector.
pub type Vec3 = [f64; 3];
/// A quaternion, scalar part first.
pub type Quat = [f64; 4];
/// A 3x3 matrix, rows first.
pub type Mat3 = [[f64; 3]; 3];

pub fn dot3(a: &Vec3, b: &Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn cross3(a: &Vec3, b: &Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub fn len3(v: &Vec3) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// `MathExtra::norm3`: unit length, unchanged if zero.
pub fn norm3(v: &mut Vec3) {
    let val = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if val > 0.0 {
        let scale = 1.0 / val.sqrt();
        v[0] *= scale;
        v[1] *= scale;
        v[2] *= scale;
    }
}

/// `matvec(ex, ey, ez, v)`: the matrix of columns ex, ey, ez times v (body to space frame).
pub fn matvec_cols(ex: &Vec3, ey: &Vec3, ez: &Vec3, v: &Vec3) -> Vec3 {
    [
        ex[0] * v[0] + ey[0] * v[1] + ez[0] * v[2],
        ex[1] * v[0] + ey[1] * v[1] + ez[1] * v[2],
        ex[2] * v[0] + ey[2] * v[1] + ez[2] * v[2],
    ]
}

/// `transpose_matvec(ex, ey, ez, v)`: space to body frame.
pub fn transpose_matvec_cols(ex: &Vec3, ey: &Vec3, ez: &Vec3, v: &Vec3) -> Vec3 {
    [
        ex[0] * v[0] + ex[1] * v[1] + ex[2] * v[2],
        ey[0] * v[0] + ey[1] * v[1] + ey[2] * v[2],
        ez[0] * v[0] + ez[1] * v[1] + ez[2] * v[2],
    ]
}

/// `matvec(m, v)`.
pub fn matvec(m: &Mat3, v: &Vec3) -> Vec3 {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

/// `transpose_matvec(m, v)`.
pub fn transpose_matvec(m: &Mat3, v: &Vec3) -> Vec3 {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

/// `MathExtra::qnormalize`.
pub fn qnormalize(q: &mut Quat) {
    let norm = 1.0 / (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    q[0] *= norm;
    q[1] *= norm;
    q[2] *= norm;
    q[3] *= norm;
}

/// `MathExtra::vecquat`: the vector `a` (a quaternion of zero scalar part) times `b`.
pub fn vecquat(a: &Vec3, b: &Quat) -> Quat {
    [
        -a[0] * b[1] - a[1] * b[2] - a[2] * b[3],
        b[0] * a[0] + a[1] * b[3] - a[2] * b[2],
        b[0] * a[1] + a[2] * b[1] - a[0] * b[3],
        b[0] * a[2] + a[0] * b[2] - a[1] * b[1],
    ]
}

/// `MathExtra::quatquat`: a b.
pub fn quatquat(a: &Quat, b: &Quat) -> Quat {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + b[0] * a[1] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] + b[0] * a[2] + a[3] * b[1] - a[1] * b[3],
        a[0] * b[3] + b[0] * a[3] + a[1] * b[2] - a[2] * b[1],
    ]
}

/// `MathExtra::axisangle_to_quat` (a unit axis `v`).
pub fn axisangle_to_quat(v: &Vec3, angle: f64) -> Quat {
    let halfa = 0.5 * angle;
    let sina = halfa.sin();
    [halfa.cos(), v[0] * sina, v[1] * sina, v[2] * sina]
}

/// `MathExtra::quat_to_mat`: the rotation matrix of a unit quaternion.
pub fn quat_to_mat(q: &Quat) -> Mat3 {
    let w2 = q[0] * q[0];
    let i2 = q[1] * q[1];
    let j2 = q[2] * q[2];
    let k2 = q[3] * q[3];
    let twoij = 2.0 * q[1] * q[2];
    let twoik = 2.0 * q[1] * q[3];
    let twojk = 2.0 * q[2] * q[3];
    let twoiw = 2.0 * q[1] * q[0];
    let twojw = 2.0 * q[2] * q[0];
    let twokw = 2.0 * q[3] * q[0];
    [
        [w2 + i2 - j2 - k2, twoij - twokw, twojw + twoik],
        [twoij + twokw, w2 - i2 + j2 - k2, twojk - twoiw],
        [twoik - twojw, twojk + twoiw, w2 - i2 - j2 + k2],
    ]
}

/// `MathExtra::q_to_exyz`: the principal axes of a quaternion.
pub fn q_to_exyz(q: &Quat) -> (Vec3, Vec3, Vec3) {
    let ex = [
        q[0] * q[0] + q[1] * q[1] - q[2] * q[2] - q[3] * q[3],
        2.0 * (q[1] * q[2] + q[0] * q[3]),
        2.0 * (q[1] * q[3] - q[0] * q[2]),
    ];
    let ey = [
        2.0 * (q[1] * q[2] - q[0] * q[3]),
        q[0] * q[0] - q[1] * q[1] + q[2] * q[2] - q[3] * q[3],
        2.0 * (q[2] * q[3] + q[0] * q[1]),
    ];
    let ez = [
        2.0 * (q[1] * q[3] + q[0] * q[2]),
        2.0 * (q[2] * q[3] - q[0] * q[1]),
        q[0] * q[0] - q[1] * q[1] - q[2] * q[2] + q[3] * q[3],
    ];
    (ex, ey, ez)
}

/// `MathExtra::exyz_to_q`: the quaternion of right-handed principal axes.
pub fn exyz_to_q(ex: &Vec3, ey: &Vec3, ez: &Vec3) -> Quat {
    let q0sq = 0.25 * (ex[0] + ey[1] + ez[2] + 1.0);
    let q1sq = q0sq - 0.5 * (ey[1] + ez[2]);
    let q2sq = q0sq - 0.5 * (ex[0] + ez[2]);
    let q3sq = q0sq - 0.5 * (ex[0] + ey[1]);
    let mut q = [0.0; 4];
    if q0sq >= 0.25 {
        q[0] = q0sq.sqrt();
        q[1] = (ey[2] - ez[1]) / (4.0 * q[0]);
        q[2] = (ez[0] - ex[2]) / (4.0 * q[0]);
        q[3] = (ex[1] - ey[0]) / (4.0 * q[0]);
    } else if q1sq >= 0.25 {
        q[1] = q1sq.sqrt();
        q[0] = (ey[2] - ez[1]) / (4.0 * q[1]);
        q[2] = (ey[0] + ex[1]) / (4.0 * q[1]);
        q[3] = (ex[2] + ez[0]) / (4.0 * q[1]);
    } else if q2sq >= 0.25 {
        q[2] = q2sq.sqrt();
        q[0] = (ez[0] - ex[2]) / (4.0 * q[2]);
        q[1] = (ey[0] + ex[1]) / (4.0 * q[2]);
        q[3] = (ez[1] + ey[2]) / (4.0 * q[2]);
    } else if q3sq >= 0.25 {
        q[3] = q3sq.sqrt();
        q[0] = (ex[1] - ey[0]) / (4.0 * q[3]);
        q[1] = (ez[0] + ex[2]) / (4.0 * q[3]);
        q[2] = (ez[1] + ey[2]) / (4.0 * q[3]);
    }
    qnormalize(&mut q);
    q
}

/// `MathExtra::angmom_to_omega`: the space-frame angular velocity of angular momentum `m` for
/// principal axes ex, ey, ez and principal moments `idiag` (a zero moment: no rotation about it).
pub fn angmom_to_omega(m: &Vec3, ex: &Vec3, ey: &Vec3, ez: &Vec3, idiag: &Vec3) -> Vec3 {
    let w0 = if idiag[0] == 0.0 {
        0.0
    } else {
        (m[0] * ex[0] + m[1] * ex[1] + m[2] * ex[2]) / idiag[0]
    };
    let w1 = if idiag[1] == 0.0 {
        0.0
    } else {
        (m[0] * ey[0] + m[1] * ey[1] + m[2] * ey[2]) / idiag[1]
    };
    let w2 = if idiag[2] == 0.0 {
        0.0
    } else {
        (m[0] * ez[0] + m[1] * ez[1] + m[2] * ez[2]) / idiag[2]
    };
    [
        w0 * ex[0] + w1 * ey[0] + w2 * ez[0],
        w0 * ex[1] + w1 * ey[1] + w2 * ez[1],
        w0 * ex[2] + w1 * ey[2] + w2 * ez[2],
    ]
}

/// `MathExtra::mq_to_omega`: angular velocity from angular momentum and orientation.
pub fn mq_to_omega(m: &Vec3, q: &Quat, moments: &Vec3) -> Vec3 {
    let rot = quat_to_mat(q);
    let mut wbody = transpose_matvec(&rot, m);
    for k in 0..3 {
        if moments[k] == 0.0 {
            wbody[k] = 0.0;
        } else {
            wbody[k] /= moments[k];
        }
    }
    matvec(&rot, &wbody)
}

/// `MathExtra::richardson`: a full step of dq/dt = w q / 2 by Richardson extrapolation, the
/// angular velocity `w` recomputed at the half step from the angular momentum `m` (it is left
/// at that value, as LAMMPS leaves it).
pub fn richardson(q: &mut Quat, m: &Vec3, w: &mut Vec3, moments: &Vec3, dtq: f64) {
    let wq = vecquat(w, q);
    let mut qfull = [
        q[0] + dtq * wq[0],
        q[1] + dtq * wq[1],
        q[2] + dtq * wq[2],
        q[3] + dtq * wq[3],
    ];
    qnormalize(&mut qfull);
    let mut qhalf = [
        q[0] + 0.5 * dtq * wq[0],
        q[1] + 0.5 * dtq * wq[1],
        q[2] + 0.5 * dtq * wq[2],
        q[3] + 0.5 * dtq * wq[3],
    ];
    qnormalize(&mut qhalf);
    *w = mq_to_omega(m, &qhalf, moments);
    let wq = vecquat(w, &qhalf);
    qhalf[0] += 0.5 * dtq * wq[0];
    qhalf[1] += 0.5 * dtq * wq[1];
    qhalf[2] += 0.5 * dtq * wq[2];
    qhalf[3] += 0.5 * dtq * wq[3];
    qnormalize(&mut qhalf);
    q[0] = 2.0 * qhalf[0] - qfull[0];
    q[1] = 2.0 * qhalf[1] - qfull[1];
    q[2] = 2.0 * qhalf[2] - qfull[2];
    q[3] = 2.0 * qhalf[3] - qfull[3];
    qnormalize(q);
}

/// How [`jacobi3`] orders the eigenvalues.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sort {
    /// LAMMPS's default (`sort = -1`), as `Molecule::compute_inertia` calls it
    Decreasing,
    /// `sort = 1`, as fix rigid/small calls it (in 2d the z axis comes last)
    Increasing,
}

/// `MathEigen::jacobi3`: the eigenvalues and eigenvectors of a symmetric 3x3 matrix by cyclic
/// Jacobi rotations at the largest off-diagonal entry (Andrew Jewett's `Jacobi::Diagonalize`,
/// 50 sweeps at most), sorted; `evec[k][i]` is component k of eigenvector i (the eigenvectors are
/// the columns, as LAMMPS returns them). None when the iterations did not converge.
pub fn jacobi3(mat: &Mat3, sort: Sort) -> Option<(Vec3, Mat3)> {
    const N: usize = 3;
    // M: the upper triangle is the matrix being diagonalised; the lower one holds backups
    let mut m = [[0.0f64; 3]; 3];
    for i in 0..N {
        for j in i..N {
            m[i][j] = mat[i][j];
        }
    }
    let mut evec = [[0.0f64; 3]; 3];
    for (i, row) in evec.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    let max_entry_row = |m: &Mat3, i: usize| -> usize {
        let mut j_max = i + 1;
        for j in i + 2..N {
            if m[i][j].abs() > m[i][j_max].abs() {
                j_max = j;
            }
        }
        j_max
    };
    let mut max_idx_row = [0usize; 3];
    for i in 0..N - 1 {
        max_idx_row[i] = max_entry_row(&m, i);
    }
    let max_num_iters = 50 * N * (N - 1) / 2;
    let mut n_iters = 0;
    while n_iters < max_num_iters {
        // MaxEntry
        let mut i = 0;
        let mut j = max_idx_row[0];
        let mut max_entry = m[i][j].abs();
        for ii in 1..N - 1 {
            let jj = max_idx_row[ii];
            if m[ii][jj].abs() > max_entry {
                max_entry = m[ii][jj].abs();
                i = ii;
                j = jj;
            }
        }
        if m[i][i] + m[i][j] == m[i][i] && m[j][j] + m[i][j] == m[j][j] {
            m[i][j] = 0.0;
            max_idx_row[i] = max_entry_row(&m, i);
        }
        if m[i][j] == 0.0 {
            break;
        }
        // CalcRot
        let mut t = 1.0;
        let m_jj_ii = m[j][j] - m[i][i];
        if m_jj_ii != 0.0 {
            let mut kappa = m_jj_ii;
            t = 0.0;
            let m_ij = m[i][j];
            if m_ij != 0.0 {
                kappa /= 2.0 * m_ij;
                t = 1.0 / ((1.0 + kappa * kappa).sqrt() + kappa.abs());
                if kappa < 0.0 {
                    t = -t;
                }
            }
        }
        let c = 1.0 / (1.0 + t * t).sqrt();
        let s = c * t;
        // ApplyRot
        m[i][i] -= t * m[i][j];
        m[j][j] += t * m[i][j];
        m[i][j] = 0.0;
        for w in 0..i {
            m[i][w] = m[w][i];
            m[w][i] = c * m[w][i] - s * m[w][j];
            if i == max_idx_row[w] {
                max_idx_row[w] = max_entry_row(&m, w);
            } else if m[w][i].abs() > m[w][max_idx_row[w]].abs() {
                max_idx_row[w] = i;
            }
        }
        for w in i + 1..j {
            m[w][i] = m[i][w];
            m[i][w] = c * m[i][w] - s * m[w][j];
        }
        for w in j + 1..N {
            m[w][i] = m[i][w];
            m[i][w] = c * m[i][w] - s * m[j][w];
        }
        max_idx_row[i] = max_entry_row(&m, i);
        for w in 0..i {
            m[w][j] = s * m[i][w] + c * m[w][j];
            if j == max_idx_row[w] {
                max_idx_row[w] = max_entry_row(&m, w);
            } else if m[w][j].abs() > m[w][max_idx_row[w]].abs() {
                max_idx_row[w] = j;
            }
        }
        for w in i + 1..j {
            m[w][j] = s * m[w][i] + c * m[w][j];
            if j == max_idx_row[w] {
                max_idx_row[w] = max_entry_row(&m, w);
            } else if m[w][j].abs() > m[w][max_idx_row[w]].abs() {
                max_idx_row[w] = j;
            }
        }
        for w in j + 1..N {
            m[j][w] = s * m[w][i] + c * m[j][w];
        }
        max_idx_row[j] = max_entry_row(&m, j);
        // ApplyRotLeft
        for v in 0..N {
            let eiv = evec[i][v];
            evec[i][v] = c * evec[i][v] - s * evec[j][v];
            evec[j][v] = s * eiv + c * evec[j][v];
        }
        n_iters += 1;
    }
    let mut eval = [m[0][0], m[1][1], m[2][2]];
    // SortRows (a selection sort, as LAMMPS's)
    for i in 0..N - 1 {
        let mut i_max = i;
        for j in i + 1..N {
            let better = match sort {
                Sort::Decreasing => eval[j] > eval[i_max],
                Sort::Increasing => eval[j] < eval[i_max],
            };
            if better {
                i_max = j;
            }
        }
        eval.swap(i, i_max);
        evec.swap(i, i_max);
    }
    if n_iters == max_num_iters {
        return None;
    }
    // the eigenvectors were rows: LAMMPS transposes them into columns
    for i in 0..N {
        for j in i + 1..N {
            let t = evec[i][j];
            evec[i][j] = evec[j][i];
            evec[j][i] = t;
        }
    }
    Some((eval, evec))
}

/// Moment of inertia factor of a solid sphere (LAMMPS `SINERTIA`), for the finite-size atoms
/// of a body or molecule.
pub const SINERTIA: f64 = 0.4;
/// Moments below this fraction of the largest are zero (LAMMPS `EPSILON` in molecule.cpp and
/// fix_rigid_small.cpp); also the tolerance of the 2d check on the z axis.
pub const EPSILON: f64 = 1.0e-7;

/// The principal moments and axes of the inertia tensor given as `xx yy zz yz xz xy`, as
/// LAMMPS's `Molecule::compute_inertia` and `FixRigidSmall::setup_bodies_static` make them:
/// `jacobi3` with `sort`, the eigenvectors as columns; with `plane` (a 2d run) the z axis put
/// third when it is not (moments and axes 1 and 2 swapped); moments below EPSILON of the
/// largest set to zero; ez turned so that (ex, ey, ez) is right-handed. None when the Jacobi
/// rotations do not converge.
pub fn principal_axes(it: &[f64; 6], sort: Sort, plane: bool) -> Option<(Vec3, Vec3, Vec3, Vec3)> {
    let tensor: Mat3 = [
        [it[0], it[5], it[4]],
        [it[5], it[1], it[3]],
        [it[4], it[3], it[2]],
    ];
    let (mut inertia, ev) = jacobi3(&tensor, sort)?;
    let ex = [ev[0][0], ev[1][0], ev[2][0]];
    let mut ey = [ev[0][1], ev[1][1], ev[2][1]];
    let mut ez = [ev[0][2], ev[1][2], ev[2][2]];
    if plane && (ez[0].abs() > EPSILON || ez[1].abs() > EPSILON) {
        inertia.swap(1, 2);
        std::mem::swap(&mut ey, &mut ez);
    }
    let max = inertia[0].max(inertia[1]).max(inertia[2]);
    for v in &mut inertia {
        if *v < EPSILON * max {
            *v = 0.0;
        }
    }
    if dot3(&cross3(&ex, &ey), &ez) < 0.0 {
        ez = [-ez[0], -ez[1], -ez[2]];
    }
    Some((inertia, ex, ey, ez))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_diagonalises() {
        let a = [[2.0, 1.0, 0.5], [1.0, 3.0, 0.25], [0.5, 0.25, 4.0]];
        let (e, v) = jacobi3(&a, Sort::Increasing).unwrap();
        assert!(e[0] <= e[1] && e[1] <= e[2]);
        for k in 0..3 {
            let col = [v[0][k], v[1][k], v[2][k]];
            let av = matvec(&a, &col);
            for d in 0..3 {
                assert!((av[d] - e[k] * col[d]).abs() < 1e-12);
            }
        }
        let (e2, _) = jacobi3(&a, Sort::Decreasing).unwrap();
        assert_eq!(e2, [e[2], e[1], e[0]]);
    }

    #[test]
    fn quaternion_round_trip() {
        let mut axis = [0.3, -0.4, 0.5];
        norm3(&mut axis);
        let q = axisangle_to_quat(&axis, 1.1);
        let (ex, ey, ez) = q_to_exyz(&q);
        let q2 = exyz_to_q(&ex, &ey, &ez);
        for k in 0..4 {
            assert!((q[k] - q2[k]).abs() < 1e-15);
        }
        let m = quat_to_mat(&q);
        let v = [1.0, 2.0, 3.0];
        let a = matvec(&m, &v);
        let b = matvec_cols(&ex, &ey, &ez, &v);
        for k in 0..3 {
            assert!((a[k] - b[k]).abs() < 1e-14);
        }
    }
}
