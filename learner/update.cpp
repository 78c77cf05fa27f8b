#include "learner/update.hpp"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/error.hpp"

namespace lfh::learner {
namespace {

// What the hindsight samples are measured against: pi_old(a|o,g) and their advantages as they
// are (the paper's ratio), or pi_old(a|o,g') and advantages scaled by the capped off-policy
// weight (decoupled). [N] tensors over the batch's rows.
struct HindsightBase {
  torch::Tensor old_logprob, adv;
  std::vector<double> weights;  // decoupled: the uncapped weights of the hindsight samples
  int64_t capped = 0;
};

// What the original samples are measured against: the group advantages (GRPO, LfH) or, for
// PPO, GAE advantages from the critic at theta_old, normalised over the step, and the return
// targets of the value loss. [N] tensors over the batch's rows.
struct OriginalBase {
  torch::Tensor adv, returns;
  double explained_variance = 0;
};

// One micro batch's forward: every term and what the stats need.
struct MicroTerms {
  torch::Tensor grpo, hindsight, hindsight_capped, kl, value, total;
  Surrogate g, h;
  torch::Tensor orig_rows, hind_rows;  // batch rows of the samples
  torch::Tensor orig_lp, hind_lp;      // new log-probs (with grad)
  int64_t n_orig = 0, n_hind = 0;
};

torch::Tensor zero_like_loss(const torch::Tensor& t) { return t.sum() * 0.0; }

// log pi(a|o,g) of `rows` under `tokens`, without gradient.
torch::Tensor logprob_of(policy::PolicyNet& net, const StepBatch& b, const torch::Tensor& rows,
                         const torch::Tensor& tokens) {
  torch::NoGradGuard ng;
  return net->log_prob(
      net->mean(b.frames.index_select(0, rows), tokens.index_select(0, rows), b.proprio.index_select(0, rows)),
      b.actions.index_select(0, rows));
}

// V(o, g) of every row under its original instruction, without gradient.
std::vector<float> values_of(policy::PolicyNet& net, ValueHead& value, const StepBatch& b, int micro_batch) {
  torch::NoGradGuard ng;
  std::vector<torch::Tensor> parts;
  for (int64_t at = 0; at < b.rows; at += micro_batch) {
    const int64_t end = std::min<int64_t>(at + micro_batch, b.rows);
    const auto trunk =
        net->trunk(net->stem(b.frames.slice(0, at, end)), net->encode_instruction(b.orig_tokens.slice(0, at, end)),
                   b.proprio.slice(0, at, end));
    parts.push_back(value->forward(trunk));
  }
  const auto v = torch::cat(parts).to(torch::kCPU, torch::kFloat32).contiguous();
  return {v.data_ptr<float>(), v.data_ptr<float>() + v.numel()};
}

double variance(const std::vector<double>& x) {
  if (x.size() < 2) return 0;
  double mean = 0, ss = 0;
  for (double v : x) mean += v / static_cast<double>(x.size());
  for (double v : x) ss += (v - mean) * (v - mean);
  return ss / static_cast<double>(x.size() - 1);
}

// Zero mean and unit standard deviation over the step's samples, as PPO does: the scale of the
// returns is the critic's business, not the policy step's.
void normalise(std::vector<float>& x) {
  const std::vector<double> d(x.begin(), x.end());
  double mean = 0;
  for (double v : d) mean += v / static_cast<double>(d.size());
  const double sd = std::sqrt(variance(d));
  for (auto& v : x) v = static_cast<float>((v - mean) / (sd + 1e-8));
}

// 1 - Var(return - V) / Var(return): the share of the returns' variance the critic explains.
double explained_variance(const std::vector<float>& returns, const std::vector<float>& values) {
  std::vector<double> r(returns.begin(), returns.end()), err(returns.size());
  for (size_t k = 0; k < r.size(); ++k) err[k] = r[k] - values[k];
  const double var_r = variance(r);
  return var_r > 0 ? 1.0 - variance(err) / var_r : 0.0;
}

OriginalBase original_base(policy::PolicyNet& net, ValueHead* value, const StepBatch& b, const UpdateOptions& o) {
  if (!o.ppo) return {b.orig_adv, {}, 0};
  if (!value) throw Error("learner update: ppo needs a value head");
  const std::vector<float> v = values_of(net, *value, b, o.micro_batch);
  const auto reward = b.reward.to(torch::kCPU).contiguous();
  std::vector<float> adv(b.rows), ret(b.rows);
  for (size_t t = 0; t + 1 < b.trajectory_begin.size(); ++t) {
    const int64_t begin = b.trajectory_begin[t], end = b.trajectory_begin[t + 1];
    if (begin == end) continue;
    const Gae g = gae({v.begin() + begin, v.begin() + end}, reward.data_ptr<float>()[begin], o.gamma, o.gae_lambda);
    std::copy(g.advantages.begin(), g.advantages.end(), adv.begin() + begin);
    std::copy(g.returns.begin(), g.returns.end(), ret.begin() + begin);
  }
  normalise(adv);
  OriginalBase ob;
  ob.explained_variance = explained_variance(ret, v);
  ob.adv = torch::tensor(adv).to(b.frames.device());
  ob.returns = torch::tensor(ret).to(b.frames.device());
  return ob;
}

HindsightBase hindsight_base(policy::PolicyNet& net, const StepBatch& b, const UpdateOptions& o) {
  HindsightBase hb{b.old_logprob, b.hind_adv, {}, 0};
  if (!o.decoupled || b.hind_samples == 0) return hb;
  const auto rows = b.hind_mask.nonzero().squeeze(1);
  std::vector<torch::Tensor> parts;
  for (int64_t at = 0; at < rows.numel(); at += o.micro_batch)
    parts.push_back(
        logprob_of(net, b, rows.slice(0, at, std::min<int64_t>(at + o.micro_batch, rows.numel())), b.hind_tokens));
  const auto old_g2 = torch::cat(parts);
  const auto log_w =
      (old_g2 - b.old_logprob.index_select(0, rows)).clamp(-o.clip.log_ratio_limit, o.clip.log_ratio_limit);
  const auto w = torch::exp(log_w);
  const auto wc = w.clamp_max(o.weight_cap);
  hb.old_logprob = b.old_logprob.clone().index_copy_(0, rows, old_g2);
  hb.adv = b.hind_adv.clone().index_copy_(0, rows, b.hind_adv.index_select(0, rows) * wc);
  const auto wd = w.to(torch::kCPU, torch::kFloat64).contiguous();
  hb.weights.assign(wd.data_ptr<double>(), wd.data_ptr<double>() + wd.numel());
  hb.capped = w.gt(o.weight_cap).sum().item<int64_t>();
  return hb;
}

MicroTerms forward_micro(policy::PolicyNet& net, const StepBatch& b, const torch::Tensor& rows, const UpdateOptions& o,
                         const OriginalBase& ob, const HindsightBase& hb, policy::PolicyNet* reference,
                         ValueHead* value) {
  MicroTerms m;
  const auto features = net->stem(b.frames.index_select(0, rows));
  const auto proprio = b.proprio.index_select(0, rows);
  const auto actions = b.actions.index_select(0, rows);

  torch::Tensor trunk;  // of the original samples (PPO's value head reads it)
  const auto run = [&](const torch::Tensor& mask, const torch::Tensor& tokens, const torch::Tensor& adv,
                       const torch::Tensor& old_logprob, torch::Tensor& rows_out, torch::Tensor& lp_out, Surrogate& s,
                       torch::Tensor* trunk_out) -> int64_t {
    const auto pos = mask.index_select(0, rows).nonzero().squeeze(1);
    rows_out = rows.index_select(0, pos);
    const int64_t n = pos.numel();
    if (n == 0) {
      s.loss = zero_like_loss(features);
      return 0;
    }
    const auto lang = net->encode_instruction(tokens.index_select(0, rows_out));
    const auto h = net->trunk(features.index_select(0, pos), lang, proprio.index_select(0, pos));
    if (trunk_out) *trunk_out = h;
    lp_out = net->log_prob(net->action_mean(h), actions.index_select(0, pos));
    s = clipped_surrogate(lp_out, old_logprob.index_select(0, rows_out), adv.index_select(0, rows_out), o.clip);
    return n;
  };
  m.n_orig = run(b.orig_mask, b.orig_tokens, ob.adv, b.old_logprob, m.orig_rows, m.orig_lp, m.g, &trunk);
  m.n_hind = run(b.hind_mask, b.hind_tokens, hb.adv, hb.old_logprob, m.hind_rows, m.hind_lp, m.h, nullptr);
  m.grpo = m.g.loss;
  m.hindsight = m.h.loss;
  m.hindsight_capped = m.n_hind ? capped_hindsight(m.hindsight, o.lambda, o.cap) : m.hindsight;
  m.kl = zero_like_loss(features);
  const bool kl_hind = o.kl_hindsight && m.n_hind > 0;
  if (o.kl_beta > 0 && (m.n_orig > 0 || kl_hind)) {
    if (!reference) throw Error("learner update: kl_beta > 0 needs a reference policy");
    std::vector<torch::Tensor> lp, ref;
    if (m.n_orig > 0) {
      lp.push_back(m.orig_lp);
      ref.push_back(logprob_of(*reference, b, m.orig_rows, b.orig_tokens));
    }
    if (kl_hind) {  // under the instruction the sample is trained with
      lp.push_back(m.hind_lp);
      ref.push_back(logprob_of(*reference, b, m.hind_rows, b.hind_tokens));
    }
    m.kl = k3_kl(torch::cat(lp), torch::cat(ref));
  }
  m.value = zero_like_loss(features);
  if (o.ppo && m.n_orig > 0)
    m.value = 0.5 * ((*value)->forward(trunk) - ob.returns.index_select(0, m.orig_rows)).pow(2).mean();
  m.total = m.grpo + m.hindsight_capped + o.kl_beta * m.kl + o.value_coef * m.value;
  return m;
}

// The gradient of one term alone (the graph kept for the micro batch's backward); empty for a
// term that does not depend on the parameters (no samples of its kind).
std::vector<torch::Tensor> grads_of(const torch::Tensor& loss, const std::vector<torch::Tensor>& params) {
  if (!loss.requires_grad()) return {};
  return torch::autograd::grad({loss}, params, {}, /*retain_graph=*/true, false, /*allow_unused=*/true);
}

double dot(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
    if (a[i].defined() && b[i].defined()) s += (a[i] * b[i]).sum().item<double>();
  return s;
}

// Rows cut into consecutive spans of at most `limit` samples (a row counts its samples).
std::vector<std::pair<size_t, size_t>> spans(const std::vector<int64_t>& order, const std::vector<int>& samples,
                                             size_t begin, size_t end, int limit) {
  std::vector<std::pair<size_t, size_t>> out;
  size_t start = begin;
  int acc = 0;
  for (size_t i = begin; i < end; ++i) {
    const int s = samples[order[i]];
    if (acc > 0 && acc + s > limit) {
      out.emplace_back(start, i);
      start = i;
      acc = 0;
    }
    acc += s;
  }
  if (start < end) out.emplace_back(start, end);
  return out;
}

}  // namespace

UpdateOptions update_options(const LearnerConfig& c, double cap, double lambda) {
  UpdateOptions o;
  o.epochs = c.epochs;
  o.micro_batch = c.micro_batch;
  o.global_batch = c.global_batch;
  o.clip.eps_low = c.clip_low;
  o.clip.eps_high = c.clip_high;
  o.clip.dual_clip = c.dual_clip;
  o.clip.log_ratio_limit = c.log_ratio_limit;
  o.lambda = lambda;
  o.cap = cap;
  o.kl_beta = c.kl_beta;
  o.kl_hindsight = c.kl_hindsight;
  o.grad_clip = c.grad_clip;
  o.decoupled = c.hindsight_ratio == "decoupled";
  o.weight_cap = c.hindsight_weight_cap;
  o.ppo = uses_critic(c);
  o.gamma = c.ppo.gamma;
  o.gae_lambda = c.ppo.gae_lambda;
  o.value_coef = c.ppo.value_coef;
  return o;
}

UpdateStats update(policy::PolicyNet& net, torch::optim::Optimizer& optimizer, const StepBatch& b,
                   const UpdateOptions& o, std::mt19937_64& rng, policy::PolicyNet* reference, ValueHead* value) {
  UpdateStats st;
  if (b.rows == 0) return st;
  net->train();
  std::vector<torch::Tensor> params;
  for (const auto& p : net->parameters())
    if (p.requires_grad()) params.push_back(p);
  if (value)
    for (const auto& p : (*value)->parameters()) params.push_back(p);

  std::vector<int> samples(b.rows);
  {
    const auto om = b.orig_mask.to(torch::kInt32), hm = b.hind_mask.to(torch::kInt32);
    const auto sum = (om + hm).cpu().contiguous();
    std::copy(sum.data_ptr<int>(), sum.data_ptr<int>() + b.rows, samples.begin());
  }
  const OriginalBase ob = original_base(net, value, b, o);  // before any step: theta_old
  st.value_explained_variance = ob.explained_variance;
  const HindsightBase hb = hindsight_base(net, b, o);
  if (!hb.weights.empty()) {
    st.weight_hindsight_q10 = quantile(hb.weights, 0.1);
    st.weight_hindsight_q50 = quantile(hb.weights, 0.5);
    st.weight_hindsight_q90 = quantile(hb.weights, 0.9);
    st.weight_cap_frac = static_cast<double>(hb.capped) / static_cast<double>(hb.weights.size());
  }
  std::vector<int64_t> order(b.rows);
  double clipped_g = 0, clipped_h = 0, dual = 0, n_g = 0, n_h = 0, cap_binds = 0, hind_micro = 0;
  std::vector<double> hind_ratios;
  bool first = true;
  for (int epoch = 0; epoch < o.epochs; ++epoch) {
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    for (const auto& [gb, ge] : spans(order, samples, 0, order.size(), o.global_batch)) {
      const auto micros = spans(order, samples, gb, ge, o.micro_batch);
      optimizer.zero_grad();
      for (const auto& [mb, me] : micros) {
        const auto rows =
            torch::tensor(std::vector<int64_t>(order.begin() + mb, order.begin() + me)).to(b.frames.device());
        MicroTerms m = forward_micro(net, b, rows, o, ob, hb, reference, value);
        if (first) {
          const auto gg = grads_of(m.grpo, params), gh = grads_of(m.hindsight_capped, params);
          st.grad_norm_grpo = std::sqrt(dot(gg, gg));
          st.grad_norm_hindsight = std::sqrt(dot(gh, gh));
          // Whether the hindsight term pulls the way the original one does (1), across it (0)
          // or against it (-1): where the two disagree, hindsight costs the original goals.
          if (st.grad_norm_grpo > 0 && st.grad_norm_hindsight > 0)
            st.grad_cosine = dot(gg, gh) / (st.grad_norm_grpo * st.grad_norm_hindsight);
          if (m.n_orig) st.ratio_grpo_max_dev_first = (m.g.ratio - 1.0).abs().max().item<double>();
          first = false;
        }
        (m.total / static_cast<double>(micros.size())).backward();
        st.loss_grpo += m.grpo.item<double>();
        st.loss_hindsight += m.hindsight.item<double>();
        st.loss_hindsight_capped += m.hindsight_capped.item<double>();
        st.kl += m.kl.item<double>();
        st.loss_value += m.value.item<double>();
        st.loss += m.total.item<double>();
        ++st.micro_batches;
        if (m.n_orig) {
          clipped_g += m.g.clipped.sum().item<double>();
          dual += m.g.dual_clipped.sum().item<double>();
          n_g += static_cast<double>(m.n_orig);
        }
        if (m.n_hind) {
          clipped_h += m.h.clipped.sum().item<double>();
          dual += m.h.dual_clipped.sum().item<double>();
          n_h += static_cast<double>(m.n_hind);
          ++hind_micro;
          const double lh = m.hindsight.item<double>();
          st.hindsight_losses.push_back(lh);
          cap_binds += lh > o.cap;
          if (epoch == 0) {
            const auto r = m.h.ratio.detach().cpu().contiguous();
            hind_ratios.insert(hind_ratios.end(), r.data_ptr<float>(), r.data_ptr<float>() + r.numel());
          }
        }
      }
      const double norm = o.grad_clip > 0 ? torch::nn::utils::clip_grad_norm_(params, o.grad_clip)
                                          : torch::nn::utils::clip_grad_norm_(params, 1e30);
      st.grad_norm += norm;
      optimizer.step();
      ++st.optimizer_steps;
    }
  }
  const double nm = std::max(1, st.micro_batches);
  st.loss_grpo /= nm;
  st.loss_hindsight /= nm;
  st.loss_hindsight_capped /= nm;
  st.kl /= nm;
  st.loss_value /= nm;
  st.loss /= nm;
  st.grad_norm /= std::max(1, st.optimizer_steps);
  st.clip_frac_grpo = n_g > 0 ? clipped_g / n_g : 0;
  st.clip_frac_hindsight = n_h > 0 ? clipped_h / n_h : 0;
  st.dual_clip_frac = (n_g + n_h) > 0 ? dual / (n_g + n_h) : 0;
  st.cap_bind_frac = hind_micro > 0 ? cap_binds / hind_micro : 0;
  if (!hind_ratios.empty()) {
    std::vector<double> r(hind_ratios.begin(), hind_ratios.end());
    st.ratio_hindsight_q10 = quantile(r, 0.1);
    st.ratio_hindsight_q50 = quantile(r, 0.5);
    st.ratio_hindsight_q90 = quantile(r, 0.9);
  }
  return st;
}

LossReport loss_report(policy::PolicyNet& net, const StepBatch& b, const UpdateOptions& o,
                       policy::PolicyNet* reference) {
  LossReport rep;
  if (o.ppo)
    throw Error("lfh-learner loss: algorithm ppo / lfh-ppo has no loss report (its value term needs the critic)");
  if (b.rows == 0) return rep;
  torch::NoGradGuard ng;
  net->eval();
  const auto rows = torch::arange(b.rows, torch::TensorOptions(torch::kInt64).device(b.frames.device()));
  const OriginalBase ob = original_base(net, nullptr, b, o);
  const HindsightBase hb = hindsight_base(net, b, o);
  MicroTerms m = forward_micro(net, b, rows, o, ob, hb, reference, nullptr);
  rep.loss_grpo = m.grpo.item<double>();
  rep.loss_hindsight = m.hindsight.item<double>();
  rep.loss_hindsight_capped = m.hindsight_capped.item<double>();
  rep.kl = m.kl.item<double>();
  rep.loss = m.total.item<double>();
  const auto add = [&](const torch::Tensor& rws, const torch::Tensor& lp, const Surrogate& s, const torch::Tensor& adv,
                       bool hind) {
    for (int64_t k = 0; k < rws.numel(); ++k) {
      SampleTerm t;
      t.row = rws[k].item<int64_t>();
      t.hindsight = hind;
      t.advantage = adv[t.row].item<double>();
      t.new_logprob = lp[k].item<double>();
      t.old_logprob = (hind ? hb.old_logprob : b.old_logprob)[t.row].item<double>();
      t.ratio = s.ratio[k].item<double>();
      t.clipped = s.clipped[k].item<bool>();
      rep.samples.push_back(t);
    }
  };
  if (m.n_orig) {
    add(m.orig_rows, m.orig_lp, m.g, b.orig_adv, false);
    rep.clip_frac_grpo = m.g.clipped.to(torch::kFloat64).mean().item<double>();
  }
  if (m.n_hind) {
    add(m.hind_rows, m.hind_lp, m.h, hb.adv, true);
    rep.clip_frac_hindsight = m.h.clipped.to(torch::kFloat64).mean().item<double>();
  }
  return rep;
}

}  // namespace lfh::learner
