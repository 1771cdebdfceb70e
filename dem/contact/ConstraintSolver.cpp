#include "ConstraintSolver.h"

#include "Parallel.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace fnz::dem {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// Constraint counts below this are solved on one thread (a parallel sweep costs a barrier per colour).
constexpr std::size_t parallelConstraints = 1024;
// Sweeps between checks of the whole state's residual; sweeps of split local steps before the projected
// ones take over, and the local iterations of a projected step.
constexpr int stateCheck = 20;
constexpr int cycleSweeps = 50;
constexpr int localIterations = 3;
// Contacts without load whose gap at the end of the step stays open by more than this many tolerances are
// left out of the sweeps between checks (in the 2,000-fiber shear cell ~25,000 candidates, ~1,100 loaded).
constexpr double activeMargin = 50.0;

Matrix3d cross(const Vector3d& r)
{
    Matrix3d c;
    c << 0.0, -r.z(), r.y(), r.z(), 0.0, -r.x(), -r.y(), r.x(), 0.0;
    return c;
}

// Rows of the local velocity of one side: frame (V + Omega x r) and, with rolling, Omega.
template <int D> Eigen::Matrix<double, D, 6> sideJacobian(const Matrix3d& frame, const Vector3d& r)
{
    Eigen::Matrix<double, D, 6> J = Eigen::Matrix<double, D, 6>::Zero();
    J.template block<3, 3>(0, 0) = frame;
    J.template block<3, 3>(0, 3) = -frame * cross(r);
    if constexpr (D == 6) J.template block<3, 3>(3, 3) = Matrix3d::Identity();
    return J;
}

// The wrench of local loads l (force in the frame, rolling torque in the world) on a side with arm r.
template <int D> Vector6d wrench(const Matrix3d& frame, const Vector3d& r, const Eigen::Matrix<double, D, 1>& l)
{
    const Vector3d f = frame.transpose() * l.template head<3>();
    Vector6d w;
    w.head<3>() = f;
    w.tail<3>() = r.cross(f);
    if constexpr (D == 6) w.tail<3>() += l.template tail<3>();
    return w;
}

// Local velocity of b relative to a (rows as sideJacobian).
template <int D> Eigen::Matrix<double, D, 1> localVelocity(const ContactConstraint& c, std::span<const Vector6d> U)
{
    Eigen::Matrix<double, D, 1> v = Eigen::Matrix<double, D, 1>::Zero();
    auto side = [&](int body, const Vector3d& r, double sign) {
        if (body < 0) {
            v.template head<3>() += sign * (c.frame * c.surfaceVelocity);
            return;
        }
        const Vector6d& u = U[static_cast<std::size_t>(body)];
        v.template head<3>() += sign * (c.frame * (u.head<3>() + u.tail<3>().cross(r)));
        if constexpr (D == 6) v.template tail<3>() += sign * u.tail<3>();
    };
    side(c.b, c.rb, 1.0);
    side(c.a, c.ra, -1.0);
    return v;
}

// Projection onto the disk (or ball) of radius `limit`.
template <class V> V clampNorm(const V& x, double limit)
{
    const double n = x.norm();
    return n <= limit ? x : V(x * (limit > 0.0 ? limit / n : 0.0));
}

double largestEigenvalue2(double a, double b, double d)
{
    // [[a, b], [b, d]]
    const double m = 0.5 * (a + d), r = std::sqrt(0.25 * (a - d) * (a - d) + b * b);
    return m + r;
}

struct SweepResidual {
    double residual = 0.0;
    int worst = -1;
    void take(double r, int c)
    {
        if (r > residual || (r == residual && worst >= 0 && c < worst)) {
            residual = r;
            worst = c;
        }
    }
};

} // namespace

double normalVelocity(const ContactConstraint& c, std::span<const Vector6d> U)
{
    const Vector3d n = c.frame.row(0).transpose();
    double v = 0.0;
    auto side = [&](int body, const Vector3d& r, double sign) {
        if (body < 0) {
            v += sign * n.dot(c.surfaceVelocity);
            return;
        }
        const Vector6d& u = U[static_cast<std::size_t>(body)];
        v += sign * n.dot(u.head<3>() + u.tail<3>().cross(r));
    };
    side(c.b, c.rb, 1.0);
    side(c.a, c.ra, -1.0);
    return v;
}

void ConstraintSolver::colour(std::span<const ContactConstraint> constraints, std::size_t bodies)
{
    // Greedy colouring in constraint order: the first colour used by neither body.
    const std::size_t n = constraints.size();
    std::vector<int> colourOf(n, 0);
    std::size_t words = 1;
    for (;;) {
        used_.assign(bodies * words, 0);
        bool fits = true;
        int colours = 0;
        for (std::size_t k = 0; k < n && fits; ++k) {
            const ContactConstraint& c = constraints[k];
            int chosen = -1;
            for (std::size_t w = 0; w < words && chosen < 0; ++w) {
                std::uint64_t mask = 0;
                if (c.a >= 0) mask |= used_[static_cast<std::size_t>(c.a) * words + w];
                if (c.b >= 0) mask |= used_[static_cast<std::size_t>(c.b) * words + w];
                if (~mask != 0) chosen = static_cast<int>(64 * w) + __builtin_ctzll(~mask);
            }
            if (chosen < 0) {
                fits = false;
                break;
            }
            const std::size_t w = static_cast<std::size_t>(chosen) / 64;
            const std::uint64_t bit = std::uint64_t{1} << (chosen % 64);
            if (c.a >= 0) used_[static_cast<std::size_t>(c.a) * words + w] |= bit;
            if (c.b >= 0) used_[static_cast<std::size_t>(c.b) * words + w] |= bit;
            colourOf[k] = chosen;
            colours = std::max(colours, chosen + 1);
        }
        if (!fits) {
            words *= 2;
            continue;
        }
        colourStart_.assign(static_cast<std::size_t>(colours) + 1, 0);
        for (int c : colourOf) ++colourStart_[static_cast<std::size_t>(c) + 1];
        for (std::size_t c = 0; c < static_cast<std::size_t>(colours); ++c) colourStart_[c + 1] += colourStart_[c];
        std::vector<int> fill(colourStart_.begin(), colourStart_.end() - 1);
        order_.resize(n);
        for (std::size_t k = 0; k < n; ++k) order_[static_cast<std::size_t>(fill[static_cast<std::size_t>(colourOf[k])]++)] = static_cast<int>(k);
        return;
    }
}

ConstraintReport ConstraintSolver::solve(std::span<const Matrix6d> mobility, std::span<Vector6d> velocity,
                                         std::span<const ContactConstraint> constraints, std::span<ContactLoadPair> loads,
                                         const ConstraintSettings& settings)
{
    const bool rolling = std::any_of(constraints.begin(), constraints.end(),
                                     [](const ContactConstraint& c) { return c.rollingFriction > 0.0; });
    return rolling ? run<true>(mobility, velocity, constraints, loads, settings)
                   : run<false>(mobility, velocity, constraints, loads, settings);
}

template <bool Rolling>
ConstraintReport ConstraintSolver::run(std::span<const Matrix6d> mobility, std::span<Vector6d> U,
                                       std::span<const ContactConstraint> constraints, std::span<ContactLoadPair> loads,
                                       const ConstraintSettings& settings)
{
    constexpr int D = Rolling ? 6 : 3;
    using Local = Eigen::Matrix<double, D, 1>;
    using Block = Eigen::Matrix<double, D, D>;
    const std::size_t n = constraints.size();
    const double dt = settings.dt;
    const bool convex = settings.cone == FrictionCone::convex;
    ConstraintReport report;
    if (n == 0) {
        report.converged = true;
        return report;
    }
    colour(constraints, mobility.size());
    auto& blocks = delassusBlocks<D>();
    blocks.resize(n);
    lambda_.resize(n);

    // The Delassus block W = J_a M_a J_a^T + J_b M_b J_b^T of contact k, computed when first needed (most
    // speculative candidates never are).
    prepared_.assign(n, 0);
    auto delassus = [&](std::size_t k) -> Block {
        if (prepared_[k]) return blocks[k];
        const ContactConstraint& c = constraints[k];
        Block W = Block::Zero();
        if (c.a >= 0) {
            const auto J = sideJacobian<D>(c.frame, c.ra);
            W += J * mobility[static_cast<std::size_t>(c.a)] * J.transpose();
        }
        if (c.b >= 0) {
            const auto J = sideJacobian<D>(c.frame, c.rb);
            W += J * mobility[static_cast<std::size_t>(c.b)] * J.transpose();
        }
        blocks[k] = W;
        prepared_[k] = 1;
        return W;
    };

    // 1. The warm start projected into the cone.
    parallelFor(n, parallelConstraints, [&](std::size_t k) {
        const ContactConstraint& c = constraints[k];
        Local l;
        l.template head<3>() = c.frame * loads[k].force;
        if constexpr (Rolling) l.template tail<3>() = loads[k].torque;
        if (c.damping > 0.0) {
            // A damper: a normal force of either sign.
            lambda_[k].setZero();
            lambda_[k][0] = l[0];
            return;
        }
        l[0] = std::max(l[0], 0.0);
        l.template segment<2>(1) = clampNorm(Eigen::Vector2d(l.template segment<2>(1)), c.friction * l[0]);
        if constexpr (Rolling) l.template tail<3>() = clampNorm(Vector3d(l.template tail<3>()), c.rollingFriction * c.rollingRadius * l[0]);
        lambda_[k].setZero();
        lambda_[k].template head<D>() = l;
    });
    // Velocities of the warm start (serial, in constraint order: the same sums for any thread count).
    for (std::size_t k = 0; k < n; ++k) {
        const ContactConstraint& c = constraints[k];
        const Local l = lambda_[k].template head<D>();
        if (l.isZero()) continue;
        if (c.b >= 0) U[static_cast<std::size_t>(c.b)] += mobility[static_cast<std::size_t>(c.b)] * wrench<D>(c.frame, c.rb, l);
        if (c.a >= 0) U[static_cast<std::size_t>(c.a)] -= mobility[static_cast<std::size_t>(c.a)] * wrench<D>(c.frame, c.ra, l);
    }

    // 2. Gauss-Seidel sweeps, colour by colour.
    bool projection = false; // the phase of projected local steps
    auto damp = [&](int k, SweepResidual& res) {
        // f = -c (v_n + W_nn (f - f_old)) at the final velocities.
        const ContactConstraint& c = constraints[static_cast<std::size_t>(k)];
        const Block W = delassus(static_cast<std::size_t>(k));
        const double f0 = lambda_[static_cast<std::size_t>(k)][0];
        const double f = c.damping * (W(0, 0) * f0 - normalVelocity(c, U)) / (1.0 + c.damping * W(0, 0));
        Local dl = Local::Zero();
        dl[0] = f - f0;
        if (dl[0] != 0.0) {
            if (c.b >= 0) U[static_cast<std::size_t>(c.b)] += mobility[static_cast<std::size_t>(c.b)] * wrench<D>(c.frame, c.rb, dl);
            if (c.a >= 0) U[static_cast<std::size_t>(c.a)] -= mobility[static_cast<std::size_t>(c.a)] * wrench<D>(c.frame, c.ra, dl);
            lambda_[static_cast<std::size_t>(k)][0] = f;
        }
        res.take(dt * std::abs(dl[0]) * W(0, 0), k);
    };
    // One contact's local step at the current velocities: its new loads and how far they move its own
    // velocities over the step (m; zero at a solution of its local law).
    auto localStep = [&](const ContactConstraint& c, Local& l, const Block& W) {
        const Local l0 = l;
        Local v = localVelocity<D>(c, U);
        v[0] += c.gap / dt;
        // Normal: the gap at the end of the step (with the convexified cone: its relaxation mu |v_t|).
        const double target = convex ? c.friction * v.template segment<2>(1).norm() : 0.0;
        const double ln = std::max(0.0, l[0] - (v[0] - target) / W(0, 0));
        v += W.col(0) * (ln - l[0]);
        l[0] = ln;
        double r = dt * std::abs(ln - l0[0]) * W(0, 0);
        if (c.friction > 0.0) {
            const double wt = largestEigenvalue2(W(1, 1), W(1, 2), W(2, 2));
            const Eigen::Vector2d lt =
                clampNorm(Eigen::Vector2d(l.template segment<2>(1) - v.template segment<2>(1) / wt), c.friction * ln);
            const Eigen::Vector2d d = lt - l.template segment<2>(1);
            v += W.template middleCols<2>(1) * d;
            l.template segment<2>(1) = lt;
            r = std::max(r, dt * d.norm() * wt);
        }
        if constexpr (Rolling) {
            if (c.rollingFriction > 0.0) {
                const Matrix3d Wr = W.template bottomRightCorner<3, 3>();
                const double wr = Eigen::SelfAdjointEigenSolver<Matrix3d>().computeDirect(Wr, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
                const Vector3d lr =
                    clampNorm(Vector3d(l.template tail<3>() - v.template tail<3>() / wr), c.rollingFriction * c.rollingRadius * ln);
                const Vector3d d = lr - l.template tail<3>();
                l.template tail<3>() = lr;
                r = std::max(r, dt * d.norm() * wr * c.rollingRadius);
            } else {
                l.template tail<3>().setZero();
            }
        }
        return r;
    };
    // The same contact's local problem solved by projection on the friction cone with De Saxce's modified
    // velocity (u_n + mu |u_t|), a few local iterations with the step 1/lambda_max(W): a different path to the
    // same exact law, used once the split steps cycle.
    auto projectedStep = [&](const ContactConstraint& c, Local& l, const Block& W) {
        const Local l0 = l;
        const Local v0 = localVelocity<D>(c, U) + Local::Unit(0) * (c.gap / dt);
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(W.template topLeftCorner<3, 3>(), Eigen::EigenvaluesOnly);
        const double rho = 1.0 / eig.eigenvalues().maxCoeff();
        for (int inner = 0; inner < localIterations; ++inner) {
            const Local v = v0 + W * (l - l0);
            Eigen::Vector3d x = l.template head<3>() - rho * v.template head<3>();
            if (!convex) x[0] -= rho * c.friction * v.template segment<2>(1).norm();
            // Projection on {|x_t| <= mu x_n}.
            const double t = x.template tail<2>().norm(), mu = c.friction;
            if (t > mu * x[0]) {
                if (mu * t <= -x[0] || (mu == 0.0 && x[0] <= 0.0)) {
                    x.setZero();
                } else if (mu == 0.0) {
                    x.template tail<2>().setZero();
                } else {
                    const double xn = (x[0] + mu * t) / (1.0 + mu * mu);
                    x[0] = xn;
                    x.template tail<2>() *= mu * xn / t;
                }
            }
            l.template head<3>() = x;
            if constexpr (Rolling) {
                const Local vr = v0 + W * (l - l0);
                const double wr = 1.0 / rho;
                l.template tail<3>() = clampNorm(Vector3d(l.template tail<3>() - vr.template tail<3>() / wr),
                                                 c.rollingFriction * c.rollingRadius * l[0]);
            }
        }
        const Local d = l - l0;
        return dt * (W * d).norm();
    };
    auto update = [&](int k, SweepResidual& res) {
        const ContactConstraint& c = constraints[static_cast<std::size_t>(k)];
        if (c.damping > 0.0) {
            damp(k, res);
            return;
        }
        Local l = lambda_[static_cast<std::size_t>(k)].template head<D>();
        // A contact without load whose gap stays open needs nothing (exact cone: its update would be zero).
        if (!convex && l[0] == 0.0 && c.gap + dt * normalVelocity(c, U) >= 0.0) return;
        const Local l0 = l;
        const double r = projection ? projectedStep(c, l, delassus(static_cast<std::size_t>(k)))
                                    : localStep(c, l, delassus(static_cast<std::size_t>(k)));
        const Local dl = l - l0;
        if (!dl.isZero()) {
            if (c.b >= 0) U[static_cast<std::size_t>(c.b)] += mobility[static_cast<std::size_t>(c.b)] * wrench<D>(c.frame, c.rb, dl);
            if (c.a >= 0) U[static_cast<std::size_t>(c.a)] -= mobility[static_cast<std::size_t>(c.a)] * wrench<D>(c.frame, c.ra, dl);
            lambda_[static_cast<std::size_t>(k)].template head<D>() = l;
        }
        res.take(r, k);
    };
    // The residual of the whole state: every contact's local step at the same velocities, not applied
    // (a sweep's corrections can cycle among redundant contacts of two bodies while the velocities, which
    // are what the law prescribes, already satisfy it).
    auto stateResidual = [&]() {
        SweepResidual worst;
        for (std::size_t k = 0; k < n; ++k) {
            const ContactConstraint& c = constraints[k];
            Local l = lambda_[k].template head<D>();
            if (c.damping > 0.0) {
                const double W = delassus(k)(0, 0);
                worst.take(dt * std::abs(c.damping * (W * l[0] - normalVelocity(c, U)) / (1.0 + c.damping * W) - l[0]) * W,
                           static_cast<int>(k));
                continue;
            }
            if (!convex && l[0] == 0.0 && c.gap + dt * normalVelocity(c, U) >= 0.0) continue;
            worst.take(localStep(c, l, delassus(k)), static_cast<int>(k));
        }
        return worst;
    };
    // The largest -(g + dt v_n) at the current velocities and where.
    auto endPenetration = [&]() {
        std::pair<double, int> worst{0.0, -1};
        for (std::size_t k = 0; k < n; ++k) {
            const ContactConstraint& c = constraints[k];
            if (c.damping > 0.0) continue;
            const double pen = -(c.gap + dt * normalVelocity(c, U));
            if (pen > worst.first) worst = {pen, static_cast<int>(k)};
        }
        return worst;
    };
    const int threads = worthParallel(n, parallelConstraints) ? threadCount() : 1;
    std::vector<SweepResidual> perThread(static_cast<std::size_t>(threads));
    const std::size_t colours = colourStart_.size() - 1;
    bool done = false;
    SweepResidual last;
    // After the first (whole) sweep the sweeps visit the working set only: a contact left out has no load
    // and a gap that stays open by more than activeMargin tolerances, so its update would be zero. Every
    // check judges the whole state and refreshes the set. (The convexified cone updates open contacts too.)
    bool useActive = false;
    const double margin = activeMargin * settings.tolerance;
    auto refreshActive = [&]() {
        activeOrder_.clear();
        activeStart_.assign(colours + 1, 0);
        for (std::size_t col = 0; col < colours; ++col) {
            for (int e = colourStart_[col]; e < colourStart_[col + 1]; ++e) {
                const int k = order_[static_cast<std::size_t>(e)];
                const ContactConstraint& c = constraints[static_cast<std::size_t>(k)];
                if (c.damping > 0.0 || lambda_[static_cast<std::size_t>(k)][0] > 0.0 || c.gap + dt * normalVelocity(c, U) < margin)
                    activeOrder_.push_back(k);
            }
            activeStart_[col + 1] = static_cast<int>(activeOrder_.size());
        }
        useActive = !convex;
    };
    // The sweeps, run by every thread of the team (the worksharing and barriers below bind to it), or by
    // this thread alone outside any parallel region: there they cost nothing, where a team of one thread
    // still pays a futex system call per barrier (measured: ~2,500 per step of the shear cell).
    const auto sweeps = [&]() {
        const std::size_t t = static_cast<std::size_t>(threadIndex());
        for (int sweep = 0; sweep < settings.maxIterations; ++sweep) {
            // The split local steps can fall into a limit cycle in frictional clusters (Coulomb's law is not
            // monotone: the friction bound moves with the normal load); past cycleSweeps the local problems
            // are solved by projection instead.
            projection = sweep >= cycleSweeps;
            SweepResidual local;
            const std::vector<int>& order = useActive ? activeOrder_ : order_;
            const std::vector<int>& start = useActive ? activeStart_ : colourStart_;
            for (std::size_t col = 0; col < colours; ++col) {
                const int begin = start[col], end = start[col + 1];
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
                for (int e = begin; e < end; ++e) update(order[static_cast<std::size_t>(e)], local);
            }
            perThread[t] = local;
#ifdef _OPENMP
#pragma omp barrier
#pragma omp single
#endif
            {
                last = SweepResidual{};
                for (const SweepResidual& p : perThread) last.take(p.residual, p.worst);
                report.iterations = sweep + 1;
                report.updates += static_cast<double>(useActive ? activeOrder_.size() : order_.size());
                // Converged when the last sweep corrected nothing by more than the tolerance and no gap
                // ends the step below -tolerance (a sweep's later updates can reopen an earlier one), or,
                // checked every stateCheck sweeps, when the state itself is within the tolerance. With
                // frozen bounds a quiet sweep only solves Tresca's law: the state decides.
                const bool quiet = last.residual <= settings.tolerance;
                if (quiet || (sweep + 1) % stateCheck == 0) {
                    const double penetration = endPenetration().first;
                    done = quiet && !projection && !useActive && penetration <= settings.tolerance;
                    if (!done) {
                        const SweepResidual state = stateResidual();
                        if (state.residual <= settings.tolerance && penetration <= settings.tolerance) {
                            done = true;
                            last = state;
                        }
                    }
                    if (!done) refreshActive();
                } else if (sweep == 0) {
                    refreshActive();
                }
                report.projected = report.projected || projection;
            }
            if (done) break;
        }
    };
    if (threads > 1) {
#ifdef _OPENMP
#pragma omp parallel num_threads(threads)
#endif
        sweeps();
    } else {
        sweeps();
    }
    const std::pair<double, int> pen = endPenetration();
    if (!done) {
        // Out of sweeps: the state itself may still be within the tolerance (last checked up to stateCheck
        // sweeps ago); its residual is what the report gives either way.
        last = stateResidual();
        done = last.residual <= settings.tolerance && pen.first <= settings.tolerance;
    }
    report.residual = std::max(last.residual, pen.first);
    report.worst = last.residual >= pen.first ? last.worst : pen.second;
    report.converged = done;

    // 3. Loads in the world frame.
    long active = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const ContactConstraint& c = constraints[k];
        const Local l = lambda_[k].template head<D>();
        loads[k].force = c.frame.transpose() * l.template head<3>();
        if constexpr (Rolling) loads[k].torque = l.template tail<3>();
        else loads[k].torque.setZero();
        if (l[0] > 0.0 && c.damping == 0.0) ++active;
    }
    report.penetration = std::max(pen.first, 0.0);
    report.active = active;
    return report;
}

} // namespace fnz::dem
