#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The Hybrid MPO learner step of hympo_learner_bench, written with PyTorch, for comparison.

Same flags, same work, same last line:  learner_step updates_per_s=<x> s_per_update=<y>
Run it through run_peer.sh (OpenBLAS with its AVX-512 kernel, jemalloc), see
../../docs/benchmarks.md. The step does exactly what hympo's Learner does:
  target policy at all B(T+1) states -> N samples per state -> target critic on them
  (states 0..T-1: E-step and M-step; states 1..T: V for Retrace), target critic at the replayed
  actions, Retrace targets, critic loss + Adam, temperature dual, decoupled M-step with
  Lagrange multipliers, one Adam step each. The critic's first layer is split into an
  observation part (once per state) and an action part, as in hympo, so both do the same FLOPs.
"""
import argparse
import math
import time

import torch
import torch.nn as nn
import torch.nn.functional as F


def mlp_torso(inp, hidden):
    layers = [nn.Linear(inp, hidden[0]), nn.LayerNorm(hidden[0]), nn.Tanh()]
    for a, b in zip(hidden[:-1], hidden[1:]):
        layers += [nn.Linear(a, b), nn.ELU()]
    return nn.Sequential(*layers)


class Policy(nn.Module):
    def __init__(self, obs, dc, dd, k, hidden):
        super().__init__()
        self.dc, self.dd, self.k = dc, dd, k
        self.torso = mlp_torso(obs, hidden)
        self.head = nn.Linear(hidden[-1], 2 * dc + dd * k)

    def forward(self, o):
        h = self.head(self.torso(o))
        mean = h[:, : self.dc]
        std = F.softplus(h[:, self.dc: 2 * self.dc]) + 1e-6
        logits = h[:, 2 * self.dc:].reshape(-1, self.dd, self.k)
        return mean, std, logits


class Critic(nn.Module):
    """Q(s, a) with the first layer split: W_o s once per state, W_a [a_c, onehot(a_d)] per action."""

    def __init__(self, obs, dc, dd, k, hidden):
        super().__init__()
        self.w_obs = nn.Linear(obs, hidden[0])
        self.w_act = nn.Linear(dc + dd * k, hidden[0], bias=False)
        self.norm = nn.LayerNorm(hidden[0])
        rest = []
        for a, b in zip(hidden[:-1], hidden[1:]):
            rest += [nn.Linear(a, b), nn.ELU()]
        self.rest = nn.Sequential(*rest, nn.Linear(hidden[-1], 1))
        self.k = k

    def forward(self, o, a_c, a_d, n):
        # o: (S, obs); a_c: (S*n, dc); a_d: (S*n, dd) long. Rows s*n + j belong to state s.
        z_obs = self.w_obs(o)
        onehot = F.one_hot(a_d, self.k).flatten(1).to(o.dtype)
        z = self.w_act(torch.cat([a_c, onehot], 1)).view(-1, n, z_obs.shape[1]) + z_obs[:, None, :]
        h = torch.tanh(self.norm(z.view(-1, z_obs.shape[1])))
        return self.rest(h).view(-1)


def softplus_inv(y):
    return math.log(math.expm1(y))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--obs", type=int, default=8)
    p.add_argument("--dc", type=int, default=2)
    p.add_argument("--dd", type=int, default=2)
    p.add_argument("--k", type=int, default=3)
    p.add_argument("--batch", type=int, default=256)
    p.add_argument("--seq", type=int, default=5)
    p.add_argument("--samples", type=int, default=20)
    p.add_argument("--policy-hidden", default="256,256")
    p.add_argument("--q-hidden", default="256,256")
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--seconds", type=float, default=3.0)
    a = p.parse_args()
    torch.set_num_threads(a.threads)
    torch.manual_seed(1)
    ph = [int(x) for x in a.policy_hidden.split(",")]
    qh = [int(x) for x in a.q_hidden.split(",")]
    B, T, N, dc, dd, k = a.batch, a.seq, a.samples, a.dc, a.dd, a.k
    eps, eps_m, eps_s, eps_d, gamma = 0.1, 1e-3, 1e-5, 1e-4, 0.99

    policy, target_policy = Policy(a.obs, dc, dd, k, ph), Policy(a.obs, dc, dd, k, ph)
    critic, target_critic = Critic(a.obs, dc, dd, k, qh), Critic(a.obs, dc, dd, k, qh)
    target_policy.load_state_dict(policy.state_dict())
    target_critic.load_state_dict(critic.state_dict())
    for prm in list(target_policy.parameters()) + list(target_critic.parameters()):
        prm.requires_grad_(False)
    duals = torch.tensor([softplus_inv(1.0), softplus_inv(1.0), softplus_inv(10.0), softplus_inv(1.0)],
                         requires_grad=True)
    opt_pi = torch.optim.Adam(policy.parameters(), lr=3e-4)
    opt_q = torch.optim.Adam(critic.parameters(), lr=3e-4)
    opt_d = torch.optim.Adam([duals], lr=1e-2)

    # Synthetic replayed batch, time-major rows t*B + b as in hympo.
    obs = torch.randn((T + 1) * B, a.obs)
    act_c = torch.rand(T * B, dc) * 2 - 1
    act_d = torch.randint(0, k, (T * B, dd))
    rew = torch.randn(T * B)
    disc = torch.ones(T * B)
    log_b = torch.full((T * B,), -1.0)

    def log_prob(mean, std, logits, ac, ad):
        lp = (-0.5 * ((ac - mean) / std) ** 2 - torch.log(std) - 0.5 * math.log(2 * math.pi)).sum(-1)
        lsm = torch.log_softmax(logits, -1)
        return lp + lsm.gather(-1, ad.unsqueeze(-1)).squeeze(-1).sum(-1)

    def step():
        with torch.no_grad():
            m_old, s_old, l_old = target_policy(obs)                        # all B(T+1) states
            S = m_old.shape[0]
            smp_c = (m_old[:, None, :] + s_old[:, None, :] * torch.randn(S, N, dc)).reshape(S * N, dc)
            probs = torch.softmax(l_old, -1)                                  # (S, dd, k)
            smp_d = torch.multinomial(probs.reshape(-1, k), N, replacement=True)  # (S*dd, N)
            smp_d = smp_d.view(S, dd, N).permute(0, 2, 1).reshape(S * N, dd)
            q_s = target_critic(obs, smp_c.clamp(-1, 1), smp_d, N).view(S, N)
            v_next = q_s[B:].mean(1)                                          # states 1..T
            lp_pi = log_prob(m_old[: T * B], s_old[: T * B], l_old[: T * B], act_c, act_d)
            q_t = target_critic(obs[: T * B], act_c.clamp(-1, 1), act_d, 1)
            c = torch.clamp(torch.exp(lp_pi - log_b), max=1.0)
            g = torch.empty(T * B)
            gt = rew[(T - 1) * B:] + gamma * disc[(T - 1) * B:] * v_next[(T - 1) * B:]
            g[(T - 1) * B:] = gt
            for t in range(T - 2, -1, -1):
                sl, sl1 = slice(t * B, (t + 1) * B), slice((t + 1) * B, (t + 2) * B)
                gt = rew[sl] + gamma * disc[sl] * (v_next[sl] + c[sl1] * (gt - q_t[sl1]))
                g[sl] = gt
        q = critic(obs[: T * B], act_c.clamp(-1, 1), act_d, 1)
        loss_q = 0.5 * ((q - g) ** 2).mean()
        opt_q.zero_grad(set_to_none=True)
        loss_q.backward()
        opt_q.step()

        sp = F.softplus(duals) + 1e-8
        eta, a_m, a_s, a_d = sp[0], sp[1], sp[2], sp[3]
        q_e = q_s[: T * B]
        w = torch.softmax(q_e / eta.detach(), 1)
        loss_eta = eta * eps + eta * (torch.logsumexp(q_e / eta, 1) - math.log(N)).mean()
        m, s, l = policy(obs[: T * B])
        mo, so, lo = m_old[: T * B], s_old[: T * B], l_old[: T * B]
        ac = smp_c.view(S, N, dc)[: T * B]
        ad = smp_d.view(S, N, dd)[: T * B]
        ll_m = (-0.5 * ((ac - m[:, None]) / so[:, None]) ** 2 - torch.log(so[:, None])).sum(-1)
        ll_s = (-0.5 * ((ac - mo[:, None]) / s[:, None]) ** 2 - torch.log(s[:, None])).sum(-1)
        lsm = torch.log_softmax(l, -1)
        ll_d = lsm[:, None].expand(-1, N, -1, -1).gather(-1, ad.unsqueeze(-1)).squeeze(-1).sum(-1)
        loss_ll = -(w * (ll_m + ll_s + ll_d)).sum(1).mean()
        kl_m = (((m - mo) ** 2) / (2 * so ** 2)).sum(-1).mean()
        kl_s = (torch.log(s / so) + so ** 2 / (2 * s ** 2) - 0.5).sum(-1).mean()
        lso = torch.log_softmax(lo, -1)
        kl_d = (lso.exp() * (lso - lsm)).sum(-1).mean()
        loss_pi = loss_ll + a_m.detach() * kl_m + a_s.detach() * kl_s + a_d.detach() * kl_d
        loss_duals = loss_eta + a_m * (eps_m - kl_m.detach()) + a_s * (eps_s - kl_s.detach()) + \
            a_d * (eps_d - kl_d.detach())
        opt_pi.zero_grad(set_to_none=True)
        opt_d.zero_grad(set_to_none=True)
        (loss_pi + loss_duals).backward()
        opt_pi.step()
        opt_d.step()
        with torch.no_grad():
            duals.clamp_(min=-18.0)

    # Same-run GEMM rate of torch for the step's dominant shape (target critic, 2nd layer).
    cols = B * (T + 1) * N
    h1 = qh[1] if len(qh) > 1 else 1
    xa, wa = torch.randn(cols, qh[0]), torch.randn(qh[0], h1)
    xa @ wa
    g0, reps = time.perf_counter(), 0
    while time.perf_counter() - g0 < min(1.0, a.seconds / 3):
        xa @ wa
        reps += 1
    gemm = 2.0 * cols * qh[0] * h1 * reps / (time.perf_counter() - g0) / 1e9
    print(f"torch_gemm_gflops={gemm:.1f} shape={cols}x{qh[0]}x{h1}")
    for _ in range(3):
        step()
    times = []
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < a.seconds or len(times) < 5:
        s0 = time.perf_counter()
        step()
        times.append(time.perf_counter() - s0)
    times.sort()
    med = times[len(times) // 2]
    print(f"config obs={a.obs} dc={dc} dd={dd} k={k} batch={B} seq={T} samples={N} threads={a.threads} "
          f"torch={torch.__version__}")
    print(f"steps={len(times)} median_s={med:.6f}")
    print(f"learner_step updates_per_s={1.0 / med:.2f} s_per_update={med:.6f}")


if __name__ == "__main__":
    main()
