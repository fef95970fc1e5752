#!/usr/bin/python3
"""Golden fixtures for `gamma models import-official` (tests/test_official.cpp).

Builds each official GAMMA network with the official modules (../shared/reference/gamma-release,
Apache 2.0) from its cfg with reduced widths, fixed random weights and fixed inputs, saves it as
the official code saves it (torch.save of {'epoch', 'model_state_dict', 'optimizer_state_dict'}),
and writes the inputs and the official modules' outputs as npz. Run by hand with Debian's
python3-torch (not in CI); the outputs in tests/data/official/ are committed:

    /usr/bin/python3 scripts/official-fixtures.py            # reduced widths -> tests/data/official
    /usr/bin/python3 scripts/official-fixtures.py --full OUT # the cfgs' own widths -> OUT (by hand)

Arrays in the npz files are batch first (gamma's layout); the official modules take time first,
so the script transposes for them. The modules' imports that the networks do not use
(tensorboardX, smplx, scipy, matplotlib) are stubbed; torchgeometry 0.1.2 is not in Debian, so its
three functions that RotConverter.cont2aa calls are written out below as 0.1.2 has them (the
0.1.2 masks `1 - mask` are bool tensors there, which PyTorch >= 1.2 rejects; `~mask` is the
same selection).
"""
import argparse
import copy
import os
import sys
import types

import numpy as np
import torch
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OFFICIAL = os.path.join(ROOT, "..", "shared", "reference", "gamma-release")


def rotation_matrix_to_quaternion(rotation_matrix, eps=1e-6):
    rmat_t = torch.transpose(rotation_matrix, 1, 2)
    mask_d2 = rmat_t[:, 2, 2] < eps
    mask_d0_d1 = rmat_t[:, 0, 0] > rmat_t[:, 1, 1]
    mask_d0_nd1 = rmat_t[:, 0, 0] < -rmat_t[:, 1, 1]
    t0 = 1 + rmat_t[:, 0, 0] - rmat_t[:, 1, 1] - rmat_t[:, 2, 2]
    q0 = torch.stack([rmat_t[:, 1, 2] - rmat_t[:, 2, 1], t0,
                      rmat_t[:, 0, 1] + rmat_t[:, 1, 0], rmat_t[:, 2, 0] + rmat_t[:, 0, 2]], -1)
    t0_rep = t0.repeat(4, 1).t()
    t1 = 1 - rmat_t[:, 0, 0] + rmat_t[:, 1, 1] - rmat_t[:, 2, 2]
    q1 = torch.stack([rmat_t[:, 2, 0] - rmat_t[:, 0, 2], rmat_t[:, 0, 1] + rmat_t[:, 1, 0],
                      t1, rmat_t[:, 1, 2] + rmat_t[:, 2, 1]], -1)
    t1_rep = t1.repeat(4, 1).t()
    t2 = 1 - rmat_t[:, 0, 0] - rmat_t[:, 1, 1] + rmat_t[:, 2, 2]
    q2 = torch.stack([rmat_t[:, 0, 1] - rmat_t[:, 1, 0], rmat_t[:, 2, 0] + rmat_t[:, 0, 2],
                      rmat_t[:, 1, 2] + rmat_t[:, 2, 1], t2], -1)
    t2_rep = t2.repeat(4, 1).t()
    t3 = 1 + rmat_t[:, 0, 0] + rmat_t[:, 1, 1] + rmat_t[:, 2, 2]
    q3 = torch.stack([t3, rmat_t[:, 1, 2] - rmat_t[:, 2, 1],
                      rmat_t[:, 2, 0] - rmat_t[:, 0, 2], rmat_t[:, 0, 1] - rmat_t[:, 1, 0]], -1)
    t3_rep = t3.repeat(4, 1).t()
    mask_c0 = (mask_d2 & mask_d0_d1).view(-1, 1).type_as(q0)
    mask_c1 = (mask_d2 & ~mask_d0_d1).view(-1, 1).type_as(q1)
    mask_c2 = (~mask_d2 & mask_d0_nd1).view(-1, 1).type_as(q2)
    mask_c3 = (~mask_d2 & ~mask_d0_nd1).view(-1, 1).type_as(q3)
    q = q0 * mask_c0 + q1 * mask_c1 + q2 * mask_c2 + q3 * mask_c3
    q /= torch.sqrt(t0_rep * mask_c0 + t1_rep * mask_c1 + t2_rep * mask_c2 + t3_rep * mask_c3)
    q *= 0.5
    return q


def quaternion_to_angle_axis(quaternion):
    q1, q2, q3 = quaternion[..., 1], quaternion[..., 2], quaternion[..., 3]
    sin_squared_theta = q1 * q1 + q2 * q2 + q3 * q3
    sin_theta = torch.sqrt(sin_squared_theta)
    cos_theta = quaternion[..., 0]
    two_theta = 2.0 * torch.where(cos_theta < 0.0, torch.atan2(-sin_theta, -cos_theta),
                                  torch.atan2(sin_theta, cos_theta))
    k_pos = two_theta / sin_theta
    k_neg = 2.0 * torch.ones_like(sin_theta)
    k = torch.where(sin_squared_theta > 0.0, k_pos, k_neg)
    angle_axis = torch.zeros_like(quaternion)[..., :3]
    angle_axis[..., 0] += q1 * k
    angle_axis[..., 1] += q2 * k
    angle_axis[..., 2] += q3 * k
    return angle_axis


def rotation_matrix_to_angle_axis(rotation_matrix):
    return quaternion_to_angle_axis(rotation_matrix_to_quaternion(rotation_matrix))


def install_stubs():
    def module(name, **attrs):
        m = types.ModuleType(name)
        m.__dict__.update(attrs)
        sys.modules[name] = m
        return m

    class Anything:
        def __init__(self, *a, **k):
            pass

    module("tensorboardX", SummaryWriter=Anything)
    module("smplx")
    module("scipy")
    module("scipy.spatial")
    module("scipy.spatial.transform", Rotation=Anything)
    module("matplotlib")
    module("matplotlib.pyplot")
    module("torchgeometry", rotation_matrix_to_angle_axis=rotation_matrix_to_angle_axis,
           rotation_matrix_to_quaternion=rotation_matrix_to_quaternion,
           quaternion_to_angle_axis=quaternion_to_angle_axis)
    sys.path.insert(0, OFFICIAL)


def load_cfg(name):
    with open(os.path.join(OFFICIAL, "exp_GAMMAPrimitive", "cfg", name + ".yml")) as f:
        return yaml.safe_load(f)


# The reduced widths: every layer, recursion and activation of the official cfgs stays.
REDUCED = {
    "MPVAE_1frame_v4": {"h_dim": 16, "z_dim": 8, "hdims_mlp": [24, 16]},
    "MPVAE_2frame_v4": {"h_dim": 12, "z_dim": 8, "hdims_mlp": [20, 12]},  # z: the policy's
    "MoshRegressor_v3_male": {"h_dim": 16, "n_blocks": 3},
    "MoshRegressor_v3_female": {"h_dim": 12, "n_blocks": 2},
    "MPVAEPolicy_v0": {"h_dim": 16, "z_dim": 8},
}


def build_cfgs(full, cfg_out):
    cfgs = {}
    os.makedirs(cfg_out, exist_ok=True)
    for name, change in REDUCED.items():
        c = load_cfg(name)
        if not full:
            c["modelconfig"].update(change)
        cfgs[name] = c
        with open(os.path.join(cfg_out, name + ".yml"), "w") as f:
            yaml.safe_dump({"modelconfig": c["modelconfig"]}, f, sort_keys=False)
    return cfgs


def randomize(module, gen):
    # Default inits give tiny outputs after several layers; uniform(-s, s) with s = 1/sqrt(fan_in)
    # times 1.5 keeps activations in the range where tanh and the 6D conversion are non-linear.
    with torch.no_grad():
        for name, p in module.named_parameters():
            fan_in = p.shape[-1] if p.dim() > 1 else p.shape[0]
            p.copy_((torch.rand(p.shape, generator=gen) * 2 - 1) * 1.5 / fan_in ** 0.5)


def save_ckp(path, model, epoch, adam_step=False):
    opt = torch.optim.Adam(model.parameters(), lr=3e-4)
    if adam_step:  # a real optimizer state (tensors, ints, floats, bools, tuples) to skip over
        loss = sum((p ** 2).sum() for p in model.parameters())
        loss.backward()
        before = copy.deepcopy(model.state_dict())
        opt.step()
        model.load_state_dict(before)  # the fixture's weights stay those the outputs come from
    torch.save({"epoch": epoch, "model_state_dict": model.state_dict(),
                "optimizer_state_dict": opt.state_dict()}, path)


def savez(path, **arrays):
    np.savez(path, **{k: np.ascontiguousarray(v.detach().numpy() if torch.is_tensor(v) else v,
                                              dtype=np.float32) for k, v in arrays.items()})


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--full", metavar="OUT", help="the cfgs' own widths, written to OUT")
    args = ap.parse_args()
    out = args.full or os.path.join(ROOT, "tests", "data", "official")
    os.makedirs(out, exist_ok=True)
    install_stubs()
    from models.models_GAMMA_primitive import GAMMAPrimitiveVAE, MoshRegressor, GAMMAPrimitiveCombo
    from models.models_policy import GAMMAPolicy

    cfgs = build_cfgs(bool(args.full), os.path.join(out, "cfg"))
    torch.manual_seed(0)
    gen = torch.Generator().manual_seed(31)
    n = 8 if args.full else 3  # samples per network

    def markers(*shape):  # marker coordinates of a body about the origin, metres
        return torch.randn(*shape, generator=gen) * 0.4

    # Predictors: decode(x, z, t_pred) and encode(x, y), time first.
    for name, stem, epoch in (("MPVAE_1frame_v4", "predictor_1f", 300),
                              ("MPVAE_2frame_v4", "predictor_2f", 100)):
        mc = cfgs[name]["modelconfig"]
        net = GAMMAPrimitiveVAE(mc).eval()
        randomize(net, gen)
        t_his, t_pred = mc["t_his"], mc["t_pred"]
        x = markers(t_his, n, 201)
        z = torch.randn(n, mc["z_dim"], generator=gen)
        yf = markers(t_pred, n, 201)
        with torch.no_grad():
            y = net.sample_prior(x, z)  # the official test-time path: decode(x, z, 10 - t_his)
            mu, logvar = net.encode(x, yf)
        savez(os.path.join(out, stem + "_in.npz"), x=x.transpose(0, 1), z=z,
              y_future=yf.transpose(0, 1))
        savez(os.path.join(out, stem + "_out.npz"), y=y.transpose(0, 1), mu=mu, logvar=logvar)
        if stem == "predictor_1f":
            save_ckp(os.path.join(out, stem + ".ckp"), net, epoch)
        else:
            pred_2f = net

    # Regressors: forward(markers, betas) -> [N, 93] with the 6D -> axis-angle conversion.
    for name, stem in (("MoshRegressor_v3_male", "regressor_male"),
                       ("MoshRegressor_v3_female", "regressor_female")):
        net = MoshRegressor(cfgs[name]["modelconfig"]).eval()
        randomize(net, gen)
        m = markers(4 * n, 67, 3)
        betas = torch.randn(4 * n, 10, generator=gen)
        with torch.no_grad():
            params = net(m, betas)
        savez(os.path.join(out, stem + "_in.npz"), markers=m, betas=betas)
        savez(os.path.join(out, stem + "_out.npz"), params=params)
        if stem == "regressor_male":
            save_ckp(os.path.join(out, stem + ".ckp"), net, 100, adam_step=True)
        else:
            reg_female = net

    # A GAMMAPrimitiveCombo file (predictor.* and regressor.*): the 2-frame predictor and the
    # female regressor come from it.
    combo = GAMMAPrimitiveCombo(cfgs["MPVAE_2frame_v4"]["modelconfig"],
                                cfgs["MoshRegressor_v3_female"]["modelconfig"])
    combo.predictor.load_state_dict(pred_2f.state_dict())
    combo.regressor.load_state_dict(reg_female.state_dict())
    save_ckp(os.path.join(out, "combo_2f_female.ckp"), combo, 10)

    # Policy: forward(states [t, N, 402]) -> mu, logvar (before any clamp), value [N, 1].
    mc = cfgs["MPVAEPolicy_v0"]["modelconfig"]
    net = GAMMAPolicy(mc).eval()
    randomize(net, gen)
    s = torch.randn(2, n, 402, generator=gen) * 0.5
    with torch.no_grad():
        mu, logvar, val = net(s)
    savez(os.path.join(out, "policy_in.npz"), states=s.transpose(0, 1))
    savez(os.path.join(out, "policy_out.npz"), mu=mu, logvar=logvar,
          logvar_clamped=logvar.clamp(mc["min_logvar"], mc["max_logvar"]), value=val[:, 0])
    save_ckp(os.path.join(out, "policy.ckp"), net, 25)

    if not args.full:  # the reader's own fixture: every storage type, views, shared storages
        base = torch.arange(12, dtype=torch.float32)
        torch.save({
            "half": torch.tensor([1.5, -2.25, 65504.0, 2.0 ** -24], dtype=torch.float16),
            "bf16": torch.tensor([1.0, -3.5], dtype=torch.bfloat16),
            "f64": torch.tensor([0.1, -1e300], dtype=torch.float64),
            "i64": torch.tensor([[1 << 40, -5]], dtype=torch.int64),
            "i32": torch.tensor([-7], dtype=torch.int32),
            "i16": torch.tensor([-300, 2], dtype=torch.int16),
            "i8": torch.tensor([-100], dtype=torch.int8),
            "u8": torch.tensor([255, 0], dtype=torch.uint8),
            "bool": torch.tensor([True, False]),
            "transposed": base.view(3, 4).t(),  # strides (1, 4) into base's storage
            "slice": base[5:9],                  # storage offset 5, the same storage
            "param": torch.nn.Parameter(torch.full((2,), 0.5)),
            "ints": [0, 255, 256, 65535, 65536, -1, 1 << 40, -(1 << 62)],
            "nested": {"list": [2.5, "text", None, True], "tuple": (1, (2, 3)), "bytes": b"\x00\x01"},
        }, os.path.join(out, "reader_types.ckp"))

    total = sum(os.path.getsize(os.path.join(out, f)) for f in os.listdir(out)
                if os.path.isfile(os.path.join(out, f)))
    print(f"wrote {out} ({total / 1e3:.0f} kB)")


if __name__ == "__main__":
    main()
