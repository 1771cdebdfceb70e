// The implicit elastic fiber update (backward Euler / BDF2 with Newton), per fiber: see dem/README.md,
// "Implicit elastic update".
#include "Engine.h"

#include "EngineWorkspace.h"
#include "FiberMechanics.h"
#include "Flow.h"
#include "Parallel.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace fnz::dem {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {

// Best-fit rotation Q with Q (a_k - mean a) ~ (b_k - mean b) (Kabsch, via the SVD of the covariance).
Matrix3d bestFitRotation(std::span<const Vector3d> a, std::span<const Vector3d> b)
{
    Vector3d ca = Vector3d::Zero(), cb = Vector3d::Zero();
    for (std::size_t k = 0; k < a.size(); ++k) {
        ca += a[k];
        cb += b[k];
    }
    ca /= static_cast<double>(a.size());
    cb /= static_cast<double>(b.size());
    Matrix3d H = Matrix3d::Zero();
    for (std::size_t k = 0; k < a.size(); ++k) H += (a[k] - ca) * (b[k] - cb).transpose();
    const Eigen::JacobiSVD<Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Matrix3d D = Matrix3d::Identity();
    D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
    return svd.matrixV() * D * svd.matrixU().transpose();
}

// Newton tolerance of the implicit fiber update: the iteration ends when every correction is below
// this fraction of the largest increment of the step (plus a floor of newtonFloor sphere radii or
// rad), far below the time discretisation error of any useful step.
constexpr double newtonTolerance = 1e-8;
constexpr double newtonFloor = 1e-14;
constexpr int newtonMaxIterations = 50;
// Iterations with one Jacobian before it is rebuilt at the current iterate, and the iteration count
// of a step above which the next step starts with a fresh Jacobian.
constexpr int jacobianReuseIterations = 8;
constexpr int freshJacobianAbove = 6;
// Largest number of backward Euler sub-steps a fiber may split a failed implicit step into.
constexpr int maxSubsteps = 1024;

} // namespace

void Engine::stepElasticImplicit()
{
    // Backward Euler: y1 - y0 = dt f(y1). BDF2: (y1 - y0) - (y0 - y_{-1})/3 = 2/3 dt f(y1), started
    // with one backward Euler step. Rotations are world-frame rotation vectors relative to y0.
    // A fiber whose Newton iteration fails (e.g. while it buckles: its tangent stiffness is then
    // indefinite and dt K can outweigh the drag) redoes the step as 2, 4, ... backward Euler sub-steps.
    SphereArrays& s = store_.spheres;
    const bool bdf2 = scene_.time.scheme == TimeScheme::bdf2 && step_ > 0;
    const double dt = plan_.deltaT;
    std::atomic<long> iterationsUsed{0}, substepped{0};
    parallelFor(store_.fibers.size(), serialFibers, [&](std::size_t f) {
        const int n = static_cast<int>(f);
        int iterations = solveImplicitFiber(n, time_, dt, bdf2 ? 2.0 / 3.0 : 1.0, bdf2);
        if (iterations < 0) {
            const int first = store_.fibers.firstSphere[n], count = store_.fibers.sphereCount[n];
            const std::vector<Vector3d> x0(s.x.begin() + first, s.x.begin() + first + count);
            const std::vector<Quaterniond> q0(s.q.begin() + first, s.q.begin() + first + count);
            for (int parts = 2; iterations < 0; parts *= 2) {
                if (parts > maxSubsteps)
                    fail(n, "bonds (implicit Newton)", "no convergence even in " + std::to_string(maxSubsteps) +
                                                           " backward Euler sub-steps: reduce time/deltaT");
                std::copy(x0.begin(), x0.end(), s.x.begin() + first);
                std::copy(q0.begin(), q0.end(), s.q.begin() + first);
                for (int k = 0; k < count; ++k) {
                    lastDx_[first + k] /= 2.0;
                    lastTheta_[first + k] /= 2.0;
                }
                iterations = 0;
                for (int part = 0; part < parts && iterations >= 0; ++part) {
                    const int it = solveImplicitFiber(n, time_ + part * dt / parts, dt / parts, 1.0, false);
                    iterations = it < 0 ? -1 : iterations + it;
                }
                ++substepped;
            }
            // The whole step's increment is the history of the next BDF2 step.
            for (int k = 0; k < count; ++k) {
                const int g = first + k;
                lastDx_[g] = s.x[g] - x0[k];
                const Eigen::AngleAxisd turn(s.q[g] * q0[k].conjugate());
                lastTheta_[g] = turn.angle() * turn.axis();
                s.v[g] = lastDx_[g] / dt;
                s.omega[g] = lastTheta_[g] / dt;
            }
        }
        iterationsUsed += iterations;
        if (iterations > freshJacobianAbove) work_->implicit[f]->valid = false;
    });
    stats_.newtonIterations += iterationsUsed.load();
    stats_.substeppedFibers += substepped.load();
}

int Engine::solveImplicitFiber(int n, double t0, double dt, double beta, bool bdf2)
{
    SphereArrays& s = store_.spheres;
    const FiberArrays& f = store_.fibers;
    Workspace::Scratch& w = work_->local();
    Workspace::Implicit& cache = *work_->implicit[n];
    const int first = f.firstSphere[n], count = f.sphereCount[n], dofs = 6 * count;
    const double tEnd = t0 + dt, betaDt = beta * dt;
    w.residual.resize(dofs);
    double xScale = 0.0;
    for (int k = 0; k < count; ++k) {
        const int g = first + k;
        w.R0[k] = s.q[g].toRotationMatrix();
        w.dx[k] = fixed_[g] ? Vector3d::Zero() : lastDx_[g];
        w.th[k] = fixed_[g] ? Vector3d::Zero() : lastTheta_[g];
        w.hx[k] = bdf2 ? Vector3d(lastDx_[g] / 3.0) : Vector3d::Zero();
        w.hth[k] = bdf2 ? Vector3d(lastTheta_[g] / 3.0) : Vector3d::Zero();
        xScale = std::max(xScale, s.x[g].cwiseAbs().maxCoeff());
    }
    const double a = s.radius[first];
    // Floors above round-off (corrections of a converged state are ~eps of the positions and ~eps rad).
    const double eps = std::numeric_limits<double>::epsilon();
    const double floorX = newtonFloor * a + 64.0 * eps * xScale;
    const double floorTheta = newtonFloor;
    int sinceBuild = 0;
    // Trial orientations are composed on the rotation group (R <- exp(dtheta) R, dtheta being the
    // left increment the Jacobian refers to); theta = log(R R0^T) is the step's rotation vector.
    auto rotationVector = [](const Matrix3d& R) {
        const Eigen::AngleAxisd aa(R);
        return Vector3d(aa.angle() * aa.axis());
    };
    for (int k = 0; k < count; ++k) w.cfg.R[k] = rotated(w.th[k], Quaterniond(w.R0[k])).toRotationMatrix();
    for (int it = 1; it <= newtonMaxIterations; ++it) {
        for (int k = 0; k < count; ++k) w.cfg.x[k] = s.x[first + k] + w.dx[k];
        sampleFlow(scene_.flow, tEnd, std::span(w.cfg.x.data(), count), std::span(w.u.data(), count),
                   std::span(w.w.data(), count));
        fiberBondLoads(store_, n, w.cfg, std::span(w.F.data(), count), std::span(w.T.data(), count));
        // Residual scaled by the drag: Sp (dx - h) - beta dt (Sp u + F), Cr (theta - h) - beta dt (Cr w + T).
        for (int k = 0; k < count; ++k) {
            const int g = first + k;
            if (fixed_[g]) {
                w.residual.segment<6>(6 * k).setZero();
                continue;
            }
            w.residual.segment<3>(6 * k) =
                Sp_[g] * (w.dx[k] - w.hx[k]) - betaDt * (Sp_[g] * w.u[k] + w.F[k] + loadForce(g));
            w.residual.segment<3>(6 * k + 3) =
                Cr_[g] * (w.th[k] - w.hth[k]) - betaDt * (Cr_[g] * w.w[k] + w.T[k] + loadTorque(g));
        }
        if (!w.residual.allFinite()) return -1;
        if (!cache.valid || cache.betaDt != betaDt || sinceBuild >= jacobianReuseIterations) {
            cache.builtX.assign(w.cfg.x.begin(), w.cfg.x.begin() + count);
            cache.builtR.assign(w.cfg.R.begin(), w.cfg.R.begin() + count);
            cache.builtSp.assign(Sp_.begin() + first, Sp_.begin() + first + count);
            cache.builtCr.assign(Cr_.begin() + first, Cr_.begin() + first + count);
            cache.betaDt = betaDt;
            if (!factorizeImplicitFiber(n)) return -1;
            sinceBuild = 0;
#ifdef _OPENMP
#pragma omp atomic
#endif
            ++stats_.jacobianBuilds;
        }
        solveNewtonCorrection(n, count);
        ++sinceBuild;
        double dxMax = 0.0, dthMax = 0.0, xMax = 0.0, thMax = 0.0;
        for (int k = 0; k < count; ++k) {
            w.dx[k] += w.delta.segment<3>(6 * k);
            w.cfg.R[k] = rotated(w.delta.segment<3>(6 * k + 3), Quaterniond(w.cfg.R[k])).toRotationMatrix();
            w.th[k] = rotationVector(w.cfg.R[k] * w.R0[k].transpose());
            dxMax = std::max(dxMax, w.delta.segment<3>(6 * k).norm());
            dthMax = std::max(dthMax, w.delta.segment<3>(6 * k + 3).norm());
            xMax = std::max(xMax, w.dx[k].norm());
            thMax = std::max(thMax, w.th[k].norm());
        }
        // A correction larger than the step's own increment (and than 1e-3 sphere radii) means the
        // iteration is diverging.
        if (!std::isfinite(dxMax) || !std::isfinite(dthMax) || (it > 1 && dxMax > std::max(xMax, 1e-3 * a))) {
            cache.valid = false;
            return -1;
        }
        if (dxMax <= newtonTolerance * xMax + floorX && dthMax <= newtonTolerance * thMax + floorTheta) {
            for (int k = 0; k < count; ++k) {
                const int g = first + k;
                s.x[g] += w.dx[k];
                s.q[g] = Quaterniond(w.cfg.R[k]).normalized();
                s.v[g] = w.dx[k] / dt;
                s.omega[g] = w.th[k] / dt;
                lastDx_[g] = w.dx[k];
                lastTheta_[g] = w.th[k];
            }
            return it;
        }
    }
    cache.valid = false;
    return -1;
}

bool Engine::factorizeImplicitFiber(int n)
{
    // J = diag(Sp, Cr) + beta dt K at the state recorded in the cache; the flow-gradient part of the
    // Jacobian (beta dt Sp L, below one since the flow limit bounds dt) is left to the iteration.
    Workspace::Implicit& cache = *work_->implicit[n];
    const int first = store_.fibers.firstSphere[n], count = store_.fibers.sphereCount[n], dofs = 6 * count;
    const FiberConfiguration at{cache.builtX, cache.builtR};
    const Eigen::SparseMatrix<double> K = fiberStiffness(store_, n, at);
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(static_cast<std::size_t>(K.nonZeros()) + dofs);
    for (int col = 0; col < K.outerSize(); ++col)
        for (Eigen::SparseMatrix<double>::InnerIterator e(K, col); e; ++e)
            if (!fixed_[first + e.row() / 6] && !fixed_[first + e.col() / 6])
                t.emplace_back(e.row(), e.col(), cache.betaDt * e.value());
    for (int k = 0; k < count; ++k)
        for (int c = 0; c < 6; ++c)
            t.emplace_back(6 * k + c, 6 * k + c, fixed_[first + k] ? 1.0 : c < 3 ? cache.builtSp[k] : cache.builtCr[k]);
    Eigen::SparseMatrix<double> J(dofs, dofs);
    J.setFromTriplets(t.begin(), t.end());
    cache.solver.compute(J);
    cache.valid = cache.solver.info() == Eigen::Success;
    return cache.valid;
}

void Engine::solveNewtonCorrection(int n, int count)
{
    // J delta = -r with J = D + beta dt K, D = diag(Sp, Cr). K annihilates the fiber's rigid motions
    // G (translations; rotations about the centroid), so J G = D G and the rigid part of the correction
    // is the drag balance a = -(G^T D G)^-1 G^T r (a 6x6 solve: the rigid fiber's resistance problem).
    // The sparse factorisation then only sees a residual without rigid component, and its (poorly
    // determined, when dt K/c ~ 1e10) rigid content is projected out of the answer.
    Workspace::Scratch& w = work_->local();
    const int first = store_.fibers.firstSphere[n];
    Vector3d c = Vector3d::Zero();
    for (int k = 0; k < count; ++k) c += w.cfg.x[k];
    c /= count;
    auto D = [&](int dof) { return dof % 6 < 3 ? Sp_[first + dof / 6] : Cr_[first + dof / 6]; };
    const Matrix3d Q = bestFitRotation(work_->implicit[n]->builtX, std::span<const Vector3d>(w.cfg.x.data(), count));
    auto solveRotated = [&] {
        for (int b = 0; b < 2 * count; ++b) w.residual.segment<3>(3 * b) = Q.transpose() * w.residual.segment<3>(3 * b);
        w.delta = work_->implicit[n]->solver.solve(-w.residual);
        for (int b = 0; b < 2 * count; ++b) w.delta.segment<3>(3 * b) = Q * w.delta.segment<3>(3 * b);
    };
    // A fiber with clamped spheres has no rigid motions.
    if (std::any_of(fixed_.begin() + first, fixed_.begin() + first + count, [](unsigned char f) { return f != 0; })) {
        solveRotated();
        return;
    }
    Eigen::MatrixXd& G = w.rigidModes;
    G.setZero(6 * count, 6);
    for (int k = 0; k < count; ++k) {
        for (int a = 0; a < 3; ++a) {
            const Vector3d e = Vector3d::Unit(a);
            G(6 * k + a, a) = 1.0;
            G.block<3, 1>(6 * k, 3 + a) = e.cross(w.cfg.x[k] - c);
            G(6 * k + 3 + a, 3 + a) = 1.0;
        }
    }
    Eigen::VectorXd d(6 * count);
    for (int dof = 0; dof < 6 * count; ++dof) d[dof] = D(dof);
    const Matrix6d M = G.transpose() * d.asDiagonal() * G;
    const Eigen::LDLT<Matrix6d> rigid(M);
    const Vector6d a = -rigid.solve(G.transpose() * w.residual);
    w.residual += d.cwiseProduct(G * a);

    solveRotated();
    w.delta -= G * rigid.solve(G.transpose() * d.cwiseProduct(w.delta));
    w.delta += G * a;
}

} // namespace fnz::dem
