"""Closed-form dynamics of the hybrid machine's serial chain and closed loop (GENERATED: do not edit).

Written by ``python -m hybrid5dof.machines.hybrid5dof.compiled.generate`` from
:mod:`hybrid5dof.machines.hybrid5dof.symbolic.derive`. Inputs: ``q``, ``v``, ``a`` (5,) float64 and the
parameter vector ``p`` (:mod:`hybrid5dof.machines.hybrid5dof.compiled.layout`); outputs are written into
``out``. No friction (the kernels add it). Efforts [N or N·m], masses [kg, kg·m, kg·m²].
"""

# ruff: noqa
import math

__all__ = ["mass_matrix", "bias", "rnea", "gravity", "mass_bias", "loop_mass_matrix", "loop_bias", "loop_mass_bias", "ct_stage", "loop_ct_stage"]


def mass_matrix(q, p, out):
    """Serial M(q) (5×5, armature included) into out."""
    q2 = q[1]
    q4 = q[3]
    q5 = q[4]
    m1 = p[0]
    m2 = p[10]
    mx2 = p[11]
    my2 = p[12]
    Jzz2 = p[19]
    m3 = p[20]
    mx3 = p[21]
    my3 = p[22]
    Jzz3 = p[29]
    m4 = p[30]
    mx4 = p[31]
    my4 = p[32]
    Jzz4 = p[39]
    m5 = p[40]
    mx5 = p[41]
    my5 = p[42]
    mz5 = p[43]
    Jxx5 = p[44]
    Jxy5 = p[45]
    Jxz5 = p[46]
    Jyy5 = p[47]
    Jyz5 = p[48]
    Jzz5 = p[49]
    L1 = p[51]
    Ia1 = p[53]
    Ia2 = p[54]
    Ia3 = p[55]
    Ia4 = p[56]
    Ia5 = p[57]
    x0 = math.sin(q2)
    x1 = x0**2
    x2 = math.cos(q2)
    x3 = x2**2
    x4 = math.sin(q4)
    x5 = x4**2
    x6 = m4*x1
    x7 = math.cos(q4)
    x8 = x7**2
    x9 = m4*x3
    x10 = x2*x4
    x11 = x0*x7
    x12 = x10*x11
    x13 = (1/2)*m5
    x14 = x13*x8
    x15 = x3*x5
    x16 = math.sin(q5)
    x17 = x16**2
    x18 = m5*x17
    x19 = x1*x5
    x20 = math.cos(q5)
    x21 = x20**2
    x22 = m5*x21
    x23 = x3*x8
    x24 = x13*x17
    x25 = x1*x8
    x26 = x13*x21
    x27 = L1*x0
    x28 = m4*x27
    x29 = x27*x5
    x30 = x27*x8
    x31 = L1*x7
    x32 = mx4*x7
    x33 = x2*x7
    x34 = mx5*x20
    x35 = x11*x34
    x36 = x10*x34
    x37 = math.sqrt(2)
    x38 = mx5*x16
    x39 = x33*x38
    x40 = (1/2)*x37
    x41 = my5*x20
    x42 = x33*x41
    x43 = (1/2)*x17
    x44 = x0*x4
    x45 = mz5*x37
    x46 = x44*x45
    x47 = (1/2)*x21
    x48 = mx4*x10 - 1/2*mx5*x0*x16*x37*x4 - my4*x0*x4 + my4*x33 - my5*x0*x16*x7 - 1/2*my5*x0*x20*x37*x4 - my5*x16*x2*x4 - 1/2*mz5*x17*x2*x37*x7 - 1/2*mz5*x2*x21*x37*x7 + x0*x32 + x35 + x36 + x39*x40 + x40*x42 + x43*x46 + x46*x47
    x49 = my5*x16
    x50 = L1**2
    x51 = m4*x50
    x52 = L1*my4*x4
    x53 = L1*x32
    x54 = x5*x50
    x55 = x50*x8
    x56 = x31*x49
    x57 = x31*x34
    x58 = L1*x4
    x59 = x45*x58
    x60 = x38*x58
    x61 = x41*x58
    x62 = (1/2)*Jzz5
    x63 = Jxz5*x16
    x64 = Jyz5*x20
    x65 = Jxx5*x43 + Jxy5*x16*x20 + Jyy5*x47 + Jzz4 + x62 + x63 + x64
    x66 = x37*x62 + x40*x63 + x40*x64
    out[0, 0] = Ia1 + m1 + m2*x1 + m2*x3 + m3*x1 + m3*x3 + m5*x12 + x1*x14 - x12*x18 - x12*x22 + x13*x15 + x15*x24 + x15*x26 + x18*x19 + x18*x23 + x19*x22 + x22*x23 + x24*x25 + x25*x26 + x5*x6 + x5*x9 + x6*x8 + x8*x9
    out[0, 1] = out[1, 0] = (1/2)*L1*m5*x17*x2*x4*x7 + (1/2)*L1*m5*x2*x21*x4*x7 + mx2*x2 - mx3*x0 - my2*x0 - my3*x2 - x10*x13*x31 - x14*x27 - x18*x29 - x22*x29 - x24*x30 - x26*x30 - x28*x5 - x28*x8 - x48
    out[0, 2] = out[2, 0] = (1/2)*m5*x0*x7 + (1/2)*m5*x2*x4 - x10*x24 - x10*x26 - x11*x24 - x11*x26
    out[0, 3] = out[3, 0] = -x48
    out[0, 4] = out[4, 0] = x10*x40*x49 + x11*x40*x49 - x35*x40 - x36*x40 + x38*x44 - x39 + x41*x44 - x42
    out[1, 1] = Ia2 + Jzz2 + Jzz3 + x14*x50 + x17*x59 + x18*x54 + x21*x59 + x22*x54 + x24*x55 + x26*x55 - x37*x60 - x37*x61 + x5*x51 + x51*x8 - 2*x52 + 2*x53 - 2*x56 + 2*x57 + x65
    out[1, 2] = out[2, 1] = -x13*x31 + x24*x31 + x26*x31
    out[1, 3] = out[3, 1] = -x40*x60 - x40*x61 + x43*x59 + x47*x59 - x52 + x53 - x56 + x57 + x65
    out[1, 4] = out[4, 1] = -x40*x56 + x40*x57 - x60 - x61 + x66
    out[2, 2] = Ia3 + m3 + m4 + x13 + x24 + x26
    out[2, 3] = out[3, 2] = 0
    out[2, 4] = out[4, 2] = x34*x40 - x40*x49
    out[3, 3] = Ia4 + x65
    out[3, 4] = out[4, 3] = x66
    out[4, 4] = Ia5 + Jzz5


def bias(q, v, p, out):
    """Serial h(q, v) = C(q, v) v + g(q) (5,) into out."""
    q2 = q[1]
    q4 = q[3]
    q5 = q[4]
    dq2 = v[1]
    dq4 = v[3]
    dq5 = v[4]
    mx2 = p[11]
    my2 = p[12]
    m3 = p[20]
    mx3 = p[21]
    my3 = p[22]
    m4 = p[30]
    mx4 = p[31]
    my4 = p[32]
    m5 = p[40]
    mx5 = p[41]
    my5 = p[42]
    mz5 = p[43]
    Jxx5 = p[44]
    Jxy5 = p[45]
    Jxz5 = p[46]
    Jyy5 = p[47]
    Jyz5 = p[48]
    Jzz5 = p[49]
    L1 = p[51]
    g = p[52]
    x0 = dq2**2
    x1 = math.sin(q4)
    x2 = dq2 + dq4
    x3 = x2**2
    x4 = math.cos(q4)
    x5 = L1*x0
    x6 = x4*x5
    x7 = math.sin(q5)
    x8 = math.cos(q5)
    x9 = math.sqrt(2)
    x10 = (1/2)*x9
    x11 = x10*x2
    x12 = x11*x8
    x13 = -mx5*x12 + (1/2)*my5*x2*x7*x9
    x14 = x11*x7
    x15 = g*x10
    x16 = x10*x8
    x17 = x1*x5
    x18 = -x15*x8 + x16*x17 + x6*x7
    x19 = dq5 + x11
    x20 = -my5*x19 + (1/2)*mz5*x2*x8*x9
    x21 = -dq5*mz5*x12 + m5*x18 - x13*x14 + x19*x20
    x22 = mz5*x14
    x23 = (1/2)*L1*x0*x1*x7*x9 - x15*x7 - x6*x8
    x24 = mx5*x19 - x22
    x25 = -dq5*x22 + m5*x23 + (1/2)*x13*x2*x8*x9 - x19*x24
    x26 = -m4*x6 - mx4*x3 - x21*x7 + x25*x8
    x27 = dq5*x14
    x28 = dq5*x12
    x29 = -x10*x17 - x15
    x30 = x10*(m5*x29 + mx5*x27 + my5*x28 - x12*x20 + x14*x24)
    x31 = x10*x7
    x32 = x16*x21 + x25*x31
    x33 = m4*x17 - my4*x3 - x30 + x32
    x34 = x1*x26 + x33*x4
    x35 = Jxy5*x14
    x36 = Jxz5*x14 + Jyz5*x12 + Jzz5*x19
    x37 = Jyy5*x12 + Jyz5*x19 + x35
    x38 = Jxy5*x12
    x39 = Jxx5*x14 + Jxz5*x19 + x38
    x40 = Jxz5*x28 - Jyz5*x27 + mx5*x18 - my5*x23 - x12*x39 + x14*x37
    x41 = mx4*x17 + my4*x6 + x10*x40 + x16*(-Jyy5*x27 + dq5*x38 - mx5*x29 + mz5*x23 - x14*x36 + x19*x39) + x31*(Jxx5*x28 - dq5*x35 + my5*x29 - mz5*x18 + x12*x36 - x19*x37)
    out[0] = (-mx2*x0 + my3*x0 - x34)*math.sin(q2) + (-mx3*x0 - my2*x0 - x1*x33 + x26*x4)*math.cos(q2)
    out[1] = L1*x34 + x41
    out[2] = -g*m3 - g*m4 + x30 + x32
    out[3] = x41
    out[4] = x40


def rnea(q, v, a, p, out):
    """Serial τ = M(q) a + h(q, v) (5,) into out."""
    q2 = q[1]
    q4 = q[3]
    q5 = q[4]
    dq2 = v[1]
    dq4 = v[3]
    dq5 = v[4]
    ddq1 = a[0]
    ddq2 = a[1]
    ddq3 = a[2]
    ddq4 = a[3]
    ddq5 = a[4]
    m1 = p[0]
    m2 = p[10]
    mx2 = p[11]
    my2 = p[12]
    Jzz2 = p[19]
    m3 = p[20]
    mx3 = p[21]
    my3 = p[22]
    Jzz3 = p[29]
    m4 = p[30]
    mx4 = p[31]
    my4 = p[32]
    Jzz4 = p[39]
    m5 = p[40]
    mx5 = p[41]
    my5 = p[42]
    mz5 = p[43]
    Jxx5 = p[44]
    Jxy5 = p[45]
    Jxz5 = p[46]
    Jyy5 = p[47]
    Jyz5 = p[48]
    Jzz5 = p[49]
    L1 = p[51]
    g = p[52]
    Ia1 = p[53]
    Ia2 = p[54]
    Ia3 = p[55]
    Ia4 = p[56]
    Ia5 = p[57]
    x0 = math.cos(q2)
    x1 = ddq1*x0
    x2 = dq2**2
    x3 = math.cos(q4)
    x4 = ddq2 + ddq4
    x5 = dq2 + dq4
    x6 = x5**2
    x7 = math.sin(q4)
    x8 = math.sin(q2)
    x9 = ddq1*x8
    x10 = L1*ddq2 - x9
    x11 = -L1*x2 + ddq1*x0
    x12 = x10*x7 + x11*x3
    x13 = math.cos(q5)
    x14 = math.sqrt(2)
    x15 = (1/2)*x14
    x16 = x15*x4
    x17 = ddq5 + x16
    x18 = math.sin(q5)
    x19 = x15*x5
    x20 = x18*x19
    x21 = -dq5*x20 + (1/2)*x13*x14*x4
    x22 = x13*x19
    x23 = -mx5*x22 + (1/2)*my5*x14*x18*x5
    x24 = dq5 + x19
    x25 = mx5*x24 - mz5*x20
    x26 = ddq3 - g
    x27 = x15*x26
    x28 = x10*x3 - x11*x7
    x29 = x15*x28
    x30 = x12*x13 + x18*x27 + x18*x29
    x31 = m5*x30 - my5*x17 + mz5*x21 + x22*x23 - x24*x25
    x32 = dq5*x22 + x16*x18
    x33 = -my5*x24 + (1/2)*mz5*x13*x14*x5
    x34 = -x12*x18 + x13*x27 + x13*x29
    x35 = m5*x34 + mx5*x17 - mz5*x32 - x20*x23 + x24*x33
    x36 = m4*x12 - mx4*x6 - my4*x4 + x13*x31 - x18*x35
    x37 = x27 - x29
    x38 = x15*(m5*x37 - mx5*x21 + my5*x32 + x20*x25 - x22*x33)
    x39 = x15*x18
    x40 = x13*x15
    x41 = x31*x39 + x35*x40
    x42 = m4*x28 + mx4*x4 - my4*x6 - x38 + x41
    x43 = x3*x42 + x36*x7
    x44 = Jxx5*x20 + Jxy5*x22 + Jxz5*x24
    x45 = Jxy5*x20 + Jyy5*x22 + Jyz5*x24
    x46 = Jxz5*x32 + Jyz5*x21 + Jzz5*x17 + mx5*x34 - my5*x30 + x20*x45 - x22*x44
    x47 = Jxz5*x20 + Jyz5*x22 + Jzz5*x24
    x48 = Jzz4*x4 + mx4*x28 - my4*x12 + x15*x46 + x39*(Jxx5*x32 + Jxy5*x21 + Jxz5*x17 + my5*x37 - mz5*x34 + x22*x47 - x24*x45) + x40*(Jxy5*x32 + Jyy5*x21 + Jyz5*x17 - mx5*x37 + mz5*x30 - x20*x47 + x24*x44)
    out[0] = Ia1*ddq1 + ddq1*m1 + x0*(ddq2*mx2 - ddq2*my3 + m2*x1 + m3*x1 - mx3*x2 - my2*x2 + x3*x36 - x42*x7) + x8*(ddq1*m2*x8 + ddq1*m3*x8 - ddq2*mx3 - ddq2*my2 - mx2*x2 + my3*x2 - x43)
    out[1] = Ia2*ddq2 + Jzz2*ddq2 + Jzz3*ddq2 + L1*x43 + mx2*x1 - mx3*x9 - my2*x9 - my3*x1 + x48
    out[2] = Ia3*ddq3 + m3*x26 + m4*x26 + x38 + x41
    out[3] = Ia4*ddq4 + x48
    out[4] = Ia5*ddq5 + x46


def gravity(q, p, out):
    """Serial g(q) (5,) into out."""
    q2 = q[1]
    q4 = q[3]
    q5 = q[4]
    m3 = p[20]
    m4 = p[30]
    m5 = p[40]
    mx5 = p[41]
    my5 = p[42]
    mz5 = p[43]
    L1 = p[51]
    g = p[52]
    x0 = (1/2)*g
    x1 = m5*x0
    x2 = math.cos(q5)
    x3 = math.sin(q5)
    x4 = x1*x2**2 + x1*x3**2
    x5 = x1 - x4
    x6 = x5*math.cos(q4)
    x7 = math.sqrt(2)
    x8 = x0*x7
    x9 = mx5*x8
    x10 = (1/2)*g*my5*x3*x7 - x2*x9
    x11 = (1/2)*x7
    x12 = x10*x11 + x11*x2*(-mz5*x3*x8 + x9) + x11*x3*((1/2)*g*mz5*x2*x7 - my5*x8)
    out[0] = -x5*math.sin(q4)*math.cos(q2) - x6*math.sin(q2)
    out[1] = L1*x6 + x12
    out[2] = -g*m3 - g*m4 - x1 - x4
    out[3] = x12
    out[4] = x10


def mass_bias(q, v, p, M, h):
    """Serial M(q) into M and h(q, v) into h (shared subexpressions)."""
    q2 = q[1]
    q4 = q[3]
    q5 = q[4]
    dq2 = v[1]
    dq4 = v[3]
    dq5 = v[4]
    m1 = p[0]
    m2 = p[10]
    mx2 = p[11]
    my2 = p[12]
    Jzz2 = p[19]
    m3 = p[20]
    mx3 = p[21]
    my3 = p[22]
    Jzz3 = p[29]
    m4 = p[30]
    mx4 = p[31]
    my4 = p[32]
    Jzz4 = p[39]
    m5 = p[40]
    mx5 = p[41]
    my5 = p[42]
    mz5 = p[43]
    Jxx5 = p[44]
    Jxy5 = p[45]
    Jxz5 = p[46]
    Jyy5 = p[47]
    Jyz5 = p[48]
    Jzz5 = p[49]
    L1 = p[51]
    g = p[52]
    Ia1 = p[53]
    Ia2 = p[54]
    Ia3 = p[55]
    Ia4 = p[56]
    Ia5 = p[57]
    x0 = math.sin(q2)
    x1 = x0**2
    x2 = math.cos(q2)
    x3 = x2**2
    x4 = math.sin(q4)
    x5 = x4**2
    x6 = m4*x1
    x7 = math.cos(q4)
    x8 = x7**2
    x9 = m4*x3
    x10 = x2*x4
    x11 = x0*x7
    x12 = x10*x11
    x13 = (1/2)*m5
    x14 = x13*x8
    x15 = x3*x5
    x16 = math.sin(q5)
    x17 = x16**2
    x18 = m5*x17
    x19 = x1*x5
    x20 = math.cos(q5)
    x21 = x20**2
    x22 = m5*x21
    x23 = x3*x8
    x24 = x13*x17
    x25 = x1*x8
    x26 = x13*x21
    x27 = L1*m4
    x28 = x0*x27
    x29 = L1*x0
    x30 = x29*x5
    x31 = x29*x8
    x32 = L1*x7
    x33 = mx4*x7
    x34 = x2*x7
    x35 = mx5*x20
    x36 = x11*x35
    x37 = x10*x35
    x38 = math.sqrt(2)
    x39 = (1/2)*x38
    x40 = mx5*x16
    x41 = x34*x40
    x42 = my5*x20
    x43 = x34*x42
    x44 = mz5*x17
    x45 = x0*x4
    x46 = x39*x45
    x47 = mz5*x21
    x48 = mx4*x10 - 1/2*mx5*x0*x16*x38*x4 - my4*x0*x4 + my4*x34 - my5*x0*x16*x7 - 1/2*my5*x0*x20*x38*x4 - my5*x16*x2*x4 - 1/2*mz5*x17*x2*x38*x7 - 1/2*mz5*x2*x21*x38*x7 + x0*x33 + x36 + x37 + x39*x41 + x39*x43 + x44*x46 + x46*x47
    x49 = my5*x16
    x50 = L1**2
    x51 = m4*x50
    x52 = L1*my4*x4
    x53 = L1*x33
    x54 = x5*x50
    x55 = x50*x8
    x56 = x32*x49
    x57 = x32*x35
    x58 = L1*x4
    x59 = x38*x58
    x60 = x40*x58
    x61 = x42*x58
    x62 = (1/2)*Jzz5
    x63 = Jxz5*x16
    x64 = Jyz5*x20
    x65 = (1/2)*Jxx5
    x66 = (1/2)*Jyy5
    x67 = Jxy5*x16
    x68 = Jzz4 + x17*x65 + x20*x67 + x21*x66 + x62 + x63 + x64
    x69 = x39*x58
    x70 = x38*x62 + x39*x63 + x39*x64
    x71 = dq2**2
    x72 = dq2 + dq4
    x73 = x72**2
    x74 = x27*x71
    x75 = x39*x72
    x76 = mz5*x75
    x77 = (1/2)*my5*x16*x38*x72 - x35*x75
    x78 = g*x39
    x79 = x32*x71
    x80 = x20*x39
    x81 = x58*x71
    x82 = x16*x79 - x20*x78 + x80*x81
    x83 = dq5 + x75
    x84 = -my5*x83 + (1/2)*mz5*x20*x38*x72
    x85 = -dq5*x20*x76 + m5*x82 - x16*x75*x77 + x83*x84
    x86 = x16*x76
    x87 = (1/2)*L1*x16*x38*x4*x71 - x16*x78 - x20*x79
    x88 = mx5*x83 - x86
    x89 = -dq5*x86 + m5*x87 + (1/2)*x20*x38*x72*x77 - x83*x88
    x90 = -mx4*x73 - x16*x85 + x20*x89 - x7*x74
    x91 = dq5*x75
    x92 = -x39*x81 - x78
    x93 = x16*x75
    x94 = x20*x75
    x95 = x39*(m5*x92 + x40*x91 + x42*x91 - x84*x94 + x88*x93)
    x96 = x16*x39
    x97 = x80*x85 + x89*x96
    x98 = -my4*x73 + x4*x74 - x95 + x97
    x99 = x4*x90 + x7*x98
    x100 = x38*x72
    x101 = x100*x20
    x102 = x67*x75
    x103 = Jzz5*x83 + x63*x75 + x64*x75
    x104 = Jyz5*x83 + x101*x66 + x102
    x105 = Jxy5*x94
    x106 = x100*x16
    x107 = Jxz5*x83 + x105 + x106*x65
    x108 = Jxz5*dq5*x94 - Jyz5*dq5*x93 + mx5*x82 - my5*x87 + x104*x93 - x107*x94
    x109 = mx4*x81 + my4*x79 + x108*x39 + x80*(dq5*x105 - dq5*x106*x66 - mx5*x92 + mz5*x87 - x103*x93 + x107*x83) + x96*(dq5*x101*x65 - dq5*x102 + my5*x92 - mz5*x82 + x103*x94 - x104*x83)
    M[0, 0] = Ia1 + m1 + m2*x1 + m2*x3 + m3*x1 + m3*x3 + m5*x12 + x1*x14 - x12*x18 - x12*x22 + x13*x15 + x15*x24 + x15*x26 + x18*x19 + x18*x23 + x19*x22 + x22*x23 + x24*x25 + x25*x26 + x5*x6 + x5*x9 + x6*x8 + x8*x9
    M[0, 1] = M[1, 0] = (1/2)*L1*m5*x17*x2*x4*x7 + (1/2)*L1*m5*x2*x21*x4*x7 + mx2*x2 - mx3*x0 - my2*x0 - my3*x2 - x10*x13*x32 - x14*x29 - x18*x30 - x22*x30 - x24*x31 - x26*x31 - x28*x5 - x28*x8 - x48
    M[0, 2] = M[2, 0] = (1/2)*m5*x0*x7 + (1/2)*m5*x2*x4 - x10*x24 - x10*x26 - x11*x24 - x11*x26
    M[0, 3] = M[3, 0] = -x48
    M[0, 4] = M[4, 0] = x10*x39*x49 + x11*x39*x49 - x36*x39 - x37*x39 + x40*x45 - x41 + x42*x45 - x43
    M[1, 1] = Ia2 + Jzz2 + Jzz3 + x14*x50 + x18*x54 + x22*x54 + x24*x55 + x26*x55 - x38*x60 - x38*x61 + x44*x59 + x47*x59 + x5*x51 + x51*x8 - 2*x52 + 2*x53 - 2*x56 + 2*x57 + x68
    M[1, 2] = M[2, 1] = -x13*x32 + x24*x32 + x26*x32
    M[1, 3] = M[3, 1] = -x39*x60 - x39*x61 + x44*x69 + x47*x69 - x52 + x53 - x56 + x57 + x68
    M[1, 4] = M[4, 1] = -x39*x56 + x39*x57 - x60 - x61 + x70
    M[2, 2] = Ia3 + m3 + m4 + x13 + x24 + x26
    M[2, 3] = M[3, 2] = 0
    M[2, 4] = M[4, 2] = x35*x39 - x39*x49
    M[3, 3] = Ia4 + x68
    M[3, 4] = M[4, 3] = x70
    M[4, 4] = Ia5 + Jzz5
    h[0] = x0*(-mx2*x71 + my3*x71 - x99) + x2*(-mx3*x71 - my2*x71 - x4*x98 + x7*x90)
    h[1] = L1*x99 + x109
    h[2] = -g*m3 - g*m4 + x95 + x97
    h[3] = x109
    h[4] = x108


def loop_mass_matrix(q, p, out):
    """Closed-loop machine's M(q) in φ (5×5) into out."""
    q2 = q[1]
    q4 = q[3]
    q5 = q[4]
    m1 = p[0]
    m2 = p[10]
    mx2 = p[11]
    my2 = p[12]
    Jzz2 = p[19]
    m3 = p[20]
    mx3 = p[21]
    my3 = p[22]
    Jzz3 = p[29]
    m4 = p[30]
    mx4 = p[31]
    my4 = p[32]
    Jzz4 = p[39]
    m5 = p[40]
    mx5 = p[41]
    my5 = p[42]
    mz5 = p[43]
    Jxx5 = p[44]
    Jxy5 = p[45]
    Jxz5 = p[46]
    Jyy5 = p[47]
    Jyz5 = p[48]
    Jzz5 = p[49]
    L1 = p[51]
    Ia3 = p[55]
    Ia4 = p[56]
    Ia5 = p[57]
    L3 = p[58]
    m_leg = p[59]
    Izz_block = p[60]
    Ia_screw = p[61]
    x0 = math.sin(q2)
    x1 = x0**2
    x2 = math.cos(q2)
    x3 = x2**2
    x4 = math.sin(q4)
    x5 = x4**2
    x6 = m4*x1
    x7 = math.cos(q4)
    x8 = x7**2
    x9 = m4*x3
    x10 = x2*x4
    x11 = x0*x7
    x12 = x10*x11
    x13 = (1/2)*m5
    x14 = x13*x8
    x15 = x3*x5
    x16 = math.sin(q5)
    x17 = x16**2
    x18 = m5*x17
    x19 = x1*x5
    x20 = math.cos(q5)
    x21 = x20**2
    x22 = m5*x21
    x23 = x3*x8
    x24 = x13*x17
    x25 = x1*x8
    x26 = x13*x21
    x27 = L1*x0
    x28 = m4*x27
    x29 = x27*x5
    x30 = x27*x8
    x31 = L1*x7
    x32 = mx4*x7
    x33 = x2*x7
    x34 = mx5*x20
    x35 = x11*x34
    x36 = x10*x34
    x37 = math.sqrt(2)
    x38 = mx5*x16
    x39 = x33*x38
    x40 = (1/2)*x37
    x41 = my5*x20
    x42 = x33*x41
    x43 = (1/2)*x17
    x44 = x0*x4
    x45 = mz5*x37
    x46 = x44*x45
    x47 = (1/2)*x21
    x48 = mx4*x10 - 1/2*mx5*x0*x16*x37*x4 - my4*x0*x4 + my4*x33 - my5*x0*x16*x7 - 1/2*my5*x0*x20*x37*x4 - my5*x16*x2*x4 - 1/2*mz5*x17*x2*x37*x7 - 1/2*mz5*x2*x21*x37*x7 + x0*x32 + x35 + x36 + x39*x40 + x40*x42 + x43*x46 + x46*x47
    x49 = my5*x16
    x50 = L1**2
    x51 = m4*x50
    x52 = L1*my4*x4
    x53 = L1*x32
    x54 = x5*x50
    x55 = x50*x8
    x56 = x31*x49
    x57 = x31*x34
    x58 = L1*x4
    x59 = x45*x58
    x60 = x38*x58
    x61 = x41*x58
    x62 = (1/2)*Jzz5
    x63 = Jxz5*x16
    x64 = Jyz5*x20
    x65 = Jxx5*x43 + Jxy5*x16*x20 + Jyy5*x47 + Jzz4 + x62 + x63 + x64
    x66 = x37*x62 + x40*x63 + x40*x64
    out[0, 0] = 2*Ia_screw + m1 + m2*x1 + m2*x3 + m3*x1 + m3*x3 + m5*x12 + 2*m_leg + x1*x14 - x12*x18 - x12*x22 + x13*x15 + x15*x24 + x15*x26 + x18*x19 + x18*x23 + x19*x22 + x22*x23 + x24*x25 + x25*x26 + x5*x6 + x5*x9 + x6*x8 + x8*x9
    out[0, 1] = out[1, 0] = (1/2)*L1*m5*x17*x2*x4*x7 + (1/2)*L1*m5*x2*x21*x4*x7 + mx2*x2 - mx3*x0 - my2*x0 - my3*x2 - x10*x13*x31 - x14*x27 - x18*x29 - x22*x29 - x24*x30 - x26*x30 - x28*x5 - x28*x8 - x48
    out[0, 2] = out[2, 0] = (1/2)*m5*x0*x7 + (1/2)*m5*x2*x4 - x10*x24 - x10*x26 - x11*x24 - x11*x26
    out[0, 3] = out[3, 0] = -x48
    out[0, 4] = out[4, 0] = x10*x40*x49 + x11*x40*x49 - x35*x40 - x36*x40 + x38*x44 - x39 + x41*x44 - x42
    out[1, 1] = 2*Izz_block + Jzz2 + Jzz3 + (1/2)*L3**2*(Ia_screw + m_leg)*(math.tan(q2)**2 + 1)**2 + x14*x50 + x17*x59 + x18*x54 + x21*x59 + x22*x54 + x24*x55 + x26*x55 - x37*x60 - x37*x61 + x5*x51 + x51*x8 - 2*x52 + 2*x53 - 2*x56 + 2*x57 + x65
    out[1, 2] = out[2, 1] = -x13*x31 + x24*x31 + x26*x31
    out[1, 3] = out[3, 1] = -x40*x60 - x40*x61 + x43*x59 + x47*x59 - x52 + x53 - x56 + x57 + x65
    out[1, 4] = out[4, 1] = -x40*x56 + x40*x57 - x60 - x61 + x66
    out[2, 2] = Ia3 + m3 + m4 + x13 + x24 + x26
    out[2, 3] = out[3, 2] = 0
    out[2, 4] = out[4, 2] = x34*x40 - x40*x49
    out[3, 3] = Ia4 + x65
    out[3, 4] = out[4, 3] = x66
    out[4, 4] = Ia5 + Jzz5


def loop_bias(q, v, p, out):
    """Closed-loop machine's h(q, v) in φ (5,) into out."""
    q2 = q[1]
    q4 = q[3]
    q5 = q[4]
    dq2 = v[1]
    dq4 = v[3]
    dq5 = v[4]
    mx2 = p[11]
    my2 = p[12]
    m3 = p[20]
    mx3 = p[21]
    my3 = p[22]
    m4 = p[30]
    mx4 = p[31]
    my4 = p[32]
    m5 = p[40]
    mx5 = p[41]
    my5 = p[42]
    mz5 = p[43]
    Jxx5 = p[44]
    Jxy5 = p[45]
    Jxz5 = p[46]
    Jyy5 = p[47]
    Jyz5 = p[48]
    Jzz5 = p[49]
    L1 = p[51]
    g = p[52]
    L3 = p[58]
    m_leg = p[59]
    Ia_screw = p[61]
    x0 = dq2**2
    x1 = math.sin(q4)
    x2 = dq2 + dq4
    x3 = x2**2
    x4 = math.cos(q4)
    x5 = L1*x0
    x6 = x4*x5
    x7 = math.sin(q5)
    x8 = math.cos(q5)
    x9 = math.sqrt(2)
    x10 = (1/2)*x9
    x11 = x10*x2
    x12 = x11*x8
    x13 = -mx5*x12 + (1/2)*my5*x2*x7*x9
    x14 = x11*x7
    x15 = g*x10
    x16 = x10*x8
    x17 = x1*x5
    x18 = -x15*x8 + x16*x17 + x6*x7
    x19 = dq5 + x11
    x20 = -my5*x19 + (1/2)*mz5*x2*x8*x9
    x21 = -dq5*mz5*x12 + m5*x18 - x13*x14 + x19*x20
    x22 = mz5*x14
    x23 = (1/2)*L1*x0*x1*x7*x9 - x15*x7 - x6*x8
    x24 = mx5*x19 - x22
    x25 = -dq5*x22 + m5*x23 + (1/2)*x13*x2*x8*x9 - x19*x24
    x26 = -m4*x6 - mx4*x3 - x21*x7 + x25*x8
    x27 = dq5*x14
    x28 = dq5*x12
    x29 = -x10*x17 - x15
    x30 = x10*(m5*x29 + mx5*x27 + my5*x28 - x12*x20 + x14*x24)
    x31 = x10*x7
    x32 = x16*x21 + x25*x31
    x33 = m4*x17 - my4*x3 - x30 + x32
    x34 = x1*x26 + x33*x4
    x35 = math.tan(q2)
    x36 = L3**2*dq2
    x37 = Ia_screw*x36
    x38 = m_leg*x36
    x39 = x35**5
    x40 = 2*x35**3
    x41 = Jxy5*x14
    x42 = Jxz5*x14 + Jyz5*x12 + Jzz5*x19
    x43 = Jyy5*x12 + Jyz5*x19 + x41
    x44 = Jxy5*x12
    x45 = Jxx5*x14 + Jxz5*x19 + x44
    x46 = Jxz5*x28 - Jyz5*x27 + mx5*x18 - my5*x23 - x12*x45 + x14*x43
    x47 = mx4*x17 + my4*x6 + x10*x46 + x16*(-Jyy5*x27 + dq5*x44 - mx5*x29 + mz5*x23 - x14*x42 + x19*x45) + x31*(Jxx5*x28 - dq5*x41 + my5*x29 - mz5*x18 + x12*x42 - x19*x43)
    out[0] = (-mx2*x0 + my3*x0 - x34)*math.sin(q2) + (-mx3*x0 - my2*x0 - x1*x33 + x26*x4)*math.cos(q2)
    out[1] = L1*x34 + dq2*(x35*x37 + x35*x38 + x37*x39 + x37*x40 + x38*x39 + x38*x40) + x47
    out[2] = -g*m3 - g*m4 + x30 + x32
    out[3] = x47
    out[4] = x46


def loop_mass_bias(q, v, p, M, h):
    """Closed-loop M(q) into M and h(q, v) into h (shared subexpressions)."""
    q2 = q[1]
    q4 = q[3]
    q5 = q[4]
    dq2 = v[1]
    dq4 = v[3]
    dq5 = v[4]
    m1 = p[0]
    m2 = p[10]
    mx2 = p[11]
    my2 = p[12]
    Jzz2 = p[19]
    m3 = p[20]
    mx3 = p[21]
    my3 = p[22]
    Jzz3 = p[29]
    m4 = p[30]
    mx4 = p[31]
    my4 = p[32]
    Jzz4 = p[39]
    m5 = p[40]
    mx5 = p[41]
    my5 = p[42]
    mz5 = p[43]
    Jxx5 = p[44]
    Jxy5 = p[45]
    Jxz5 = p[46]
    Jyy5 = p[47]
    Jyz5 = p[48]
    Jzz5 = p[49]
    L1 = p[51]
    g = p[52]
    Ia3 = p[55]
    Ia4 = p[56]
    Ia5 = p[57]
    L3 = p[58]
    m_leg = p[59]
    Izz_block = p[60]
    Ia_screw = p[61]
    x0 = 2*Ia_screw
    x1 = 2*m_leg
    x2 = math.sin(q2)
    x3 = x2**2
    x4 = math.cos(q2)
    x5 = x4**2
    x6 = math.sin(q4)
    x7 = x6**2
    x8 = m4*x3
    x9 = math.cos(q4)
    x10 = x9**2
    x11 = m4*x5
    x12 = x4*x6
    x13 = x2*x9
    x14 = x12*x13
    x15 = (1/2)*m5
    x16 = x10*x15
    x17 = x5*x7
    x18 = math.sin(q5)
    x19 = x18**2
    x20 = m5*x19
    x21 = x3*x7
    x22 = math.cos(q5)
    x23 = x22**2
    x24 = m5*x23
    x25 = x10*x5
    x26 = x15*x19
    x27 = x10*x3
    x28 = x15*x23
    x29 = L1*m4
    x30 = x2*x29
    x31 = L1*x2
    x32 = x31*x7
    x33 = x10*x31
    x34 = L1*x9
    x35 = mx4*x9
    x36 = x4*x9
    x37 = mx5*x22
    x38 = x13*x37
    x39 = x12*x37
    x40 = math.sqrt(2)
    x41 = (1/2)*x40
    x42 = mx5*x18
    x43 = x36*x42
    x44 = my5*x22
    x45 = x36*x44
    x46 = mz5*x19
    x47 = x2*x6
    x48 = x41*x47
    x49 = mz5*x23
    x50 = mx4*x12 - 1/2*mx5*x18*x2*x40*x6 - my4*x2*x6 + my4*x36 - my5*x18*x2*x9 - my5*x18*x4*x6 - 1/2*my5*x2*x22*x40*x6 - 1/2*mz5*x19*x4*x40*x9 - 1/2*mz5*x23*x4*x40*x9 + x2*x35 + x38 + x39 + x41*x43 + x41*x45 + x46*x48 + x48*x49
    x51 = my5*x18
    x52 = L1**2
    x53 = m4*x52
    x54 = L3**2
    x55 = math.tan(q2)
    x56 = L1*my4*x6
    x57 = L1*x35
    x58 = x52*x7
    x59 = x10*x52
    x60 = x34*x51
    x61 = x34*x37
    x62 = L1*x6
    x63 = x40*x62
    x64 = x42*x62
    x65 = x44*x62
    x66 = (1/2)*Jzz5
    x67 = Jxz5*x18
    x68 = Jyz5*x22
    x69 = (1/2)*Jxx5
    x70 = (1/2)*Jyy5
    x71 = Jxy5*x18
    x72 = Jzz4 + x19*x69 + x22*x71 + x23*x70 + x66 + x67 + x68
    x73 = x41*x62
    x74 = x40*x66 + x41*x67 + x41*x68
    x75 = dq2**2
    x76 = dq2 + dq4
    x77 = x76**2
    x78 = x29*x75
    x79 = x41*x76
    x80 = mz5*x79
    x81 = (1/2)*my5*x18*x40*x76 - x37*x79
    x82 = g*x41
    x83 = x34*x75
    x84 = x22*x41
    x85 = x62*x75
    x86 = x18*x83 - x22*x82 + x84*x85
    x87 = dq5 + x79
    x88 = -my5*x87 + (1/2)*mz5*x22*x40*x76
    x89 = -dq5*x22*x80 + m5*x86 - x18*x79*x81 + x87*x88
    x90 = x18*x80
    x91 = (1/2)*L1*x18*x40*x6*x75 - x18*x82 - x22*x83
    x92 = mx5*x87 - x90
    x93 = -dq5*x90 + m5*x91 + (1/2)*x22*x40*x76*x81 - x87*x92
    x94 = -mx4*x77 - x18*x89 + x22*x93 - x78*x9
    x95 = dq5*x79
    x96 = -x41*x85 - x82
    x97 = x18*x79
    x98 = x22*x79
    x99 = x41*(m5*x96 + x42*x95 + x44*x95 - x88*x98 + x92*x97)
    x100 = x18*x41
    x101 = x100*x93 + x84*x89
    x102 = -my4*x77 + x101 + x6*x78 - x99
    x103 = x102*x9 + x6*x94
    x104 = dq2*x54
    x105 = Ia_screw*x104
    x106 = m_leg*x104
    x107 = x55**5
    x108 = x104*x55**3
    x109 = x40*x76
    x110 = x109*x22
    x111 = x71*x79
    x112 = Jzz5*x87 + x67*x79 + x68*x79
    x113 = Jyz5*x87 + x110*x70 + x111
    x114 = Jxy5*x98
    x115 = x109*x18
    x116 = Jxz5*x87 + x114 + x115*x69
    x117 = Jxz5*dq5*x98 - Jyz5*dq5*x97 + mx5*x86 - my5*x91 + x113*x97 - x116*x98
    x118 = mx4*x85 + my4*x83 + x100*(dq5*x110*x69 - dq5*x111 + my5*x96 - mz5*x86 + x112*x98 - x113*x87) + x117*x41 + x84*(dq5*x114 - dq5*x115*x70 - mx5*x96 + mz5*x91 - x112*x97 + x116*x87)
    M[0, 0] = m1 + m2*x3 + m2*x5 + m3*x3 + m3*x5 + m5*x14 + x0 + x1 + x10*x11 + x10*x8 + x11*x7 - x14*x20 - x14*x24 + x15*x17 + x16*x3 + x17*x26 + x17*x28 + x20*x21 + x20*x25 + x21*x24 + x24*x25 + x26*x27 + x27*x28 + x7*x8
    M[0, 1] = M[1, 0] = (1/2)*L1*m5*x19*x4*x6*x9 + (1/2)*L1*m5*x23*x4*x6*x9 + mx2*x4 - mx3*x2 - my2*x2 - my3*x4 - x10*x30 - x12*x15*x34 - x16*x31 - x20*x32 - x24*x32 - x26*x33 - x28*x33 - x30*x7 - x50
    M[0, 2] = M[2, 0] = (1/2)*m5*x2*x9 + (1/2)*m5*x4*x6 - x12*x26 - x12*x28 - x13*x26 - x13*x28
    M[0, 3] = M[3, 0] = -x50
    M[0, 4] = M[4, 0] = x12*x41*x51 + x13*x41*x51 - x38*x41 - x39*x41 + x42*x47 - x43 + x44*x47 - x45
    M[1, 1] = 2*Izz_block + Jzz2 + Jzz3 + x10*x53 + x16*x52 + x20*x58 + x24*x58 + x26*x59 + x28*x59 - x40*x64 - x40*x65 + x46*x63 + x49*x63 + x53*x7 + (1/2)*x54*(Ia_screw + m_leg)*(x55**2 + 1)**2 - 2*x56 + 2*x57 - 2*x60 + 2*x61 + x72
    M[1, 2] = M[2, 1] = -x15*x34 + x26*x34 + x28*x34
    M[1, 3] = M[3, 1] = -x41*x64 - x41*x65 + x46*x73 + x49*x73 - x56 + x57 - x60 + x61 + x72
    M[1, 4] = M[4, 1] = -x41*x60 + x41*x61 - x64 - x65 + x74
    M[2, 2] = Ia3 + m3 + m4 + x15 + x26 + x28
    M[2, 3] = M[3, 2] = 0
    M[2, 4] = M[4, 2] = x37*x41 - x41*x51
    M[3, 3] = Ia4 + x72
    M[3, 4] = M[4, 3] = x74
    M[4, 4] = Ia5 + Jzz5
    h[0] = x2*(-mx2*x75 + my3*x75 - x103) + x4*(-mx3*x75 - my2*x75 - x102*x6 + x9*x94)
    h[1] = L1*x103 + dq2*(x0*x108 + x1*x108 + x105*x107 + x105*x55 + x106*x107 + x106*x55) + x118
    h[2] = -g*m3 - g*m4 + x101 + x99
    h[3] = x118
    h[4] = x117


def ct_stage(i, q, v, cp, p, fc, fp, rq, rqd, rqdd, M, h, a, tau, acc, L, y, rhs):
    """One stage of computed torque on a model equal to the plant (serial chain), all in one function.

    a = (q̈d + Kd q̇d + Kp qd) − (Kp q + Kd q̇) at reference row i (cp = [Kp, Kd]); τ = M a + h + τ_f,model;
    M q̈ = τ − h − τ_f,plant solved by Cholesky into acc. The closed form is written out here (not
    called): a call per stage cost more than the arithmetic.
    """
    for j in range(5):
        a[j] = (rqdd[i, j] + cp[5 + j] * rqd[i, j] + cp[j] * rq[i, j]) - (cp[j] * q[j] + cp[5 + j] * v[j])
    q2 = q[1]
    q4 = q[3]
    q5 = q[4]
    dq2 = v[1]
    dq4 = v[3]
    dq5 = v[4]
    m1 = p[0]
    m2 = p[10]
    mx2 = p[11]
    my2 = p[12]
    Jzz2 = p[19]
    m3 = p[20]
    mx3 = p[21]
    my3 = p[22]
    Jzz3 = p[29]
    m4 = p[30]
    mx4 = p[31]
    my4 = p[32]
    Jzz4 = p[39]
    m5 = p[40]
    mx5 = p[41]
    my5 = p[42]
    mz5 = p[43]
    Jxx5 = p[44]
    Jxy5 = p[45]
    Jxz5 = p[46]
    Jyy5 = p[47]
    Jyz5 = p[48]
    Jzz5 = p[49]
    L1 = p[51]
    g = p[52]
    Ia1 = p[53]
    Ia2 = p[54]
    Ia3 = p[55]
    Ia4 = p[56]
    Ia5 = p[57]
    x0 = math.sin(q2)
    x1 = x0**2
    x2 = math.cos(q2)
    x3 = x2**2
    x4 = math.sin(q4)
    x5 = x4**2
    x6 = m4*x1
    x7 = math.cos(q4)
    x8 = x7**2
    x9 = m4*x3
    x10 = x2*x4
    x11 = x0*x7
    x12 = x10*x11
    x13 = (1/2)*m5
    x14 = x13*x8
    x15 = x3*x5
    x16 = math.sin(q5)
    x17 = x16**2
    x18 = m5*x17
    x19 = x1*x5
    x20 = math.cos(q5)
    x21 = x20**2
    x22 = m5*x21
    x23 = x3*x8
    x24 = x13*x17
    x25 = x1*x8
    x26 = x13*x21
    x27 = L1*m4
    x28 = x0*x27
    x29 = L1*x0
    x30 = x29*x5
    x31 = x29*x8
    x32 = L1*x7
    x33 = mx4*x7
    x34 = x2*x7
    x35 = mx5*x20
    x36 = x11*x35
    x37 = x10*x35
    x38 = math.sqrt(2)
    x39 = (1/2)*x38
    x40 = mx5*x16
    x41 = x34*x40
    x42 = my5*x20
    x43 = x34*x42
    x44 = mz5*x17
    x45 = x0*x4
    x46 = x39*x45
    x47 = mz5*x21
    x48 = mx4*x10 - 1/2*mx5*x0*x16*x38*x4 - my4*x0*x4 + my4*x34 - my5*x0*x16*x7 - 1/2*my5*x0*x20*x38*x4 - my5*x16*x2*x4 - 1/2*mz5*x17*x2*x38*x7 - 1/2*mz5*x2*x21*x38*x7 + x0*x33 + x36 + x37 + x39*x41 + x39*x43 + x44*x46 + x46*x47
    x49 = my5*x16
    x50 = L1**2
    x51 = m4*x50
    x52 = L1*my4*x4
    x53 = L1*x33
    x54 = x5*x50
    x55 = x50*x8
    x56 = x32*x49
    x57 = x32*x35
    x58 = L1*x4
    x59 = x38*x58
    x60 = x40*x58
    x61 = x42*x58
    x62 = (1/2)*Jzz5
    x63 = Jxz5*x16
    x64 = Jyz5*x20
    x65 = (1/2)*Jxx5
    x66 = (1/2)*Jyy5
    x67 = Jxy5*x16
    x68 = Jzz4 + x17*x65 + x20*x67 + x21*x66 + x62 + x63 + x64
    x69 = x39*x58
    x70 = x38*x62 + x39*x63 + x39*x64
    x71 = dq2**2
    x72 = dq2 + dq4
    x73 = x72**2
    x74 = x27*x71
    x75 = x39*x72
    x76 = mz5*x75
    x77 = (1/2)*my5*x16*x38*x72 - x35*x75
    x78 = g*x39
    x79 = x32*x71
    x80 = x20*x39
    x81 = x58*x71
    x82 = x16*x79 - x20*x78 + x80*x81
    x83 = dq5 + x75
    x84 = -my5*x83 + (1/2)*mz5*x20*x38*x72
    x85 = -dq5*x20*x76 + m5*x82 - x16*x75*x77 + x83*x84
    x86 = x16*x76
    x87 = (1/2)*L1*x16*x38*x4*x71 - x16*x78 - x20*x79
    x88 = mx5*x83 - x86
    x89 = -dq5*x86 + m5*x87 + (1/2)*x20*x38*x72*x77 - x83*x88
    x90 = -mx4*x73 - x16*x85 + x20*x89 - x7*x74
    x91 = dq5*x75
    x92 = -x39*x81 - x78
    x93 = x16*x75
    x94 = x20*x75
    x95 = x39*(m5*x92 + x40*x91 + x42*x91 - x84*x94 + x88*x93)
    x96 = x16*x39
    x97 = x80*x85 + x89*x96
    x98 = -my4*x73 + x4*x74 - x95 + x97
    x99 = x4*x90 + x7*x98
    x100 = x38*x72
    x101 = x100*x20
    x102 = x67*x75
    x103 = Jzz5*x83 + x63*x75 + x64*x75
    x104 = Jyz5*x83 + x101*x66 + x102
    x105 = Jxy5*x94
    x106 = x100*x16
    x107 = Jxz5*x83 + x105 + x106*x65
    x108 = Jxz5*dq5*x94 - Jyz5*dq5*x93 + mx5*x82 - my5*x87 + x104*x93 - x107*x94
    x109 = mx4*x81 + my4*x79 + x108*x39 + x80*(dq5*x105 - dq5*x106*x66 - mx5*x92 + mz5*x87 - x103*x93 + x107*x83) + x96*(dq5*x101*x65 - dq5*x102 + my5*x92 - mz5*x82 + x103*x94 - x104*x83)
    M[0, 0] = Ia1 + m1 + m2*x1 + m2*x3 + m3*x1 + m3*x3 + m5*x12 + x1*x14 - x12*x18 - x12*x22 + x13*x15 + x15*x24 + x15*x26 + x18*x19 + x18*x23 + x19*x22 + x22*x23 + x24*x25 + x25*x26 + x5*x6 + x5*x9 + x6*x8 + x8*x9
    M[0, 1] = M[1, 0] = (1/2)*L1*m5*x17*x2*x4*x7 + (1/2)*L1*m5*x2*x21*x4*x7 + mx2*x2 - mx3*x0 - my2*x0 - my3*x2 - x10*x13*x32 - x14*x29 - x18*x30 - x22*x30 - x24*x31 - x26*x31 - x28*x5 - x28*x8 - x48
    M[0, 2] = M[2, 0] = (1/2)*m5*x0*x7 + (1/2)*m5*x2*x4 - x10*x24 - x10*x26 - x11*x24 - x11*x26
    M[0, 3] = M[3, 0] = -x48
    M[0, 4] = M[4, 0] = x10*x39*x49 + x11*x39*x49 - x36*x39 - x37*x39 + x40*x45 - x41 + x42*x45 - x43
    M[1, 1] = Ia2 + Jzz2 + Jzz3 + x14*x50 + x18*x54 + x22*x54 + x24*x55 + x26*x55 - x38*x60 - x38*x61 + x44*x59 + x47*x59 + x5*x51 + x51*x8 - 2*x52 + 2*x53 - 2*x56 + 2*x57 + x68
    M[1, 2] = M[2, 1] = -x13*x32 + x24*x32 + x26*x32
    M[1, 3] = M[3, 1] = -x39*x60 - x39*x61 + x44*x69 + x47*x69 - x52 + x53 - x56 + x57 + x68
    M[1, 4] = M[4, 1] = -x39*x56 + x39*x57 - x60 - x61 + x70
    M[2, 2] = Ia3 + m3 + m4 + x13 + x24 + x26
    M[2, 3] = M[3, 2] = 0
    M[2, 4] = M[4, 2] = x35*x39 - x39*x49
    M[3, 3] = Ia4 + x68
    M[3, 4] = M[4, 3] = x70
    M[4, 4] = Ia5 + Jzz5
    h[0] = x0*(-mx2*x71 + my3*x71 - x99) + x2*(-mx3*x71 - my2*x71 - x4*x98 + x7*x90)
    h[1] = L1*x99 + x109
    h[2] = -g*m3 - g*m4 + x95 + x97
    h[3] = x109
    h[4] = x108
    for j in range(5):
        s = 0.0
        for k in range(5):
            s += M[j, k] * a[k]
        model_effort = fc[j] * v[j]
        if fc[5 + j] != 0.0:
            model_effort += fc[5 + j] * math.tanh(v[j] / fc[10])
        plant_effort = fp[j] * v[j]
        if fp[5 + j] != 0.0:
            plant_effort += fp[5 + j] * math.tanh(v[j] / fp[10])
        tau[j] = (s + h[j]) + model_effort
        rhs[j] = (tau[j] - h[j]) - plant_effort
    for j in range(5):
        s = M[j, j]
        for k in range(j):
            s -= L[j, k] * L[j, k]
        d = math.sqrt(s)
        L[j, j] = d
        for r in range(j + 1, 5):
            s = M[r, j]
            for k in range(j):
                s -= L[r, k] * L[j, k]
            L[r, j] = s / d
    for r in range(5):
        s = rhs[r]
        for k in range(r):
            s -= L[r, k] * y[k]
        y[r] = s / L[r, r]
    for r in range(4, -1, -1):
        s = y[r]
        for k in range(r + 1, 5):
            s -= L[k, r] * acc[k]
        acc[r] = s / L[r, r]


def loop_ct_stage(i, q, v, cp, p, fc, fp, rq, rqd, rqdd, M, h, a, tau, acc, L, y, rhs):
    """One stage of computed torque on a model equal to the plant (closed loop), all in one function.

    a = (q̈d + Kd q̇d + Kp qd) − (Kp q + Kd q̇) at reference row i (cp = [Kp, Kd]); τ = M a + h + τ_f,model;
    M q̈ = τ − h − τ_f,plant solved by Cholesky into acc. The closed form is written out here (not
    called): a call per stage cost more than the arithmetic.
    """
    for j in range(5):
        a[j] = (rqdd[i, j] + cp[5 + j] * rqd[i, j] + cp[j] * rq[i, j]) - (cp[j] * q[j] + cp[5 + j] * v[j])
    q2 = q[1]
    q4 = q[3]
    q5 = q[4]
    dq2 = v[1]
    dq4 = v[3]
    dq5 = v[4]
    m1 = p[0]
    m2 = p[10]
    mx2 = p[11]
    my2 = p[12]
    Jzz2 = p[19]
    m3 = p[20]
    mx3 = p[21]
    my3 = p[22]
    Jzz3 = p[29]
    m4 = p[30]
    mx4 = p[31]
    my4 = p[32]
    Jzz4 = p[39]
    m5 = p[40]
    mx5 = p[41]
    my5 = p[42]
    mz5 = p[43]
    Jxx5 = p[44]
    Jxy5 = p[45]
    Jxz5 = p[46]
    Jyy5 = p[47]
    Jyz5 = p[48]
    Jzz5 = p[49]
    L1 = p[51]
    g = p[52]
    Ia3 = p[55]
    Ia4 = p[56]
    Ia5 = p[57]
    L3 = p[58]
    m_leg = p[59]
    Izz_block = p[60]
    Ia_screw = p[61]
    x0 = 2*Ia_screw
    x1 = 2*m_leg
    x2 = math.sin(q2)
    x3 = x2**2
    x4 = math.cos(q2)
    x5 = x4**2
    x6 = math.sin(q4)
    x7 = x6**2
    x8 = m4*x3
    x9 = math.cos(q4)
    x10 = x9**2
    x11 = m4*x5
    x12 = x4*x6
    x13 = x2*x9
    x14 = x12*x13
    x15 = (1/2)*m5
    x16 = x10*x15
    x17 = x5*x7
    x18 = math.sin(q5)
    x19 = x18**2
    x20 = m5*x19
    x21 = x3*x7
    x22 = math.cos(q5)
    x23 = x22**2
    x24 = m5*x23
    x25 = x10*x5
    x26 = x15*x19
    x27 = x10*x3
    x28 = x15*x23
    x29 = L1*m4
    x30 = x2*x29
    x31 = L1*x2
    x32 = x31*x7
    x33 = x10*x31
    x34 = L1*x9
    x35 = mx4*x9
    x36 = x4*x9
    x37 = mx5*x22
    x38 = x13*x37
    x39 = x12*x37
    x40 = math.sqrt(2)
    x41 = (1/2)*x40
    x42 = mx5*x18
    x43 = x36*x42
    x44 = my5*x22
    x45 = x36*x44
    x46 = mz5*x19
    x47 = x2*x6
    x48 = x41*x47
    x49 = mz5*x23
    x50 = mx4*x12 - 1/2*mx5*x18*x2*x40*x6 - my4*x2*x6 + my4*x36 - my5*x18*x2*x9 - my5*x18*x4*x6 - 1/2*my5*x2*x22*x40*x6 - 1/2*mz5*x19*x4*x40*x9 - 1/2*mz5*x23*x4*x40*x9 + x2*x35 + x38 + x39 + x41*x43 + x41*x45 + x46*x48 + x48*x49
    x51 = my5*x18
    x52 = L1**2
    x53 = m4*x52
    x54 = L3**2
    x55 = math.tan(q2)
    x56 = L1*my4*x6
    x57 = L1*x35
    x58 = x52*x7
    x59 = x10*x52
    x60 = x34*x51
    x61 = x34*x37
    x62 = L1*x6
    x63 = x40*x62
    x64 = x42*x62
    x65 = x44*x62
    x66 = (1/2)*Jzz5
    x67 = Jxz5*x18
    x68 = Jyz5*x22
    x69 = (1/2)*Jxx5
    x70 = (1/2)*Jyy5
    x71 = Jxy5*x18
    x72 = Jzz4 + x19*x69 + x22*x71 + x23*x70 + x66 + x67 + x68
    x73 = x41*x62
    x74 = x40*x66 + x41*x67 + x41*x68
    x75 = dq2**2
    x76 = dq2 + dq4
    x77 = x76**2
    x78 = x29*x75
    x79 = x41*x76
    x80 = mz5*x79
    x81 = (1/2)*my5*x18*x40*x76 - x37*x79
    x82 = g*x41
    x83 = x34*x75
    x84 = x22*x41
    x85 = x62*x75
    x86 = x18*x83 - x22*x82 + x84*x85
    x87 = dq5 + x79
    x88 = -my5*x87 + (1/2)*mz5*x22*x40*x76
    x89 = -dq5*x22*x80 + m5*x86 - x18*x79*x81 + x87*x88
    x90 = x18*x80
    x91 = (1/2)*L1*x18*x40*x6*x75 - x18*x82 - x22*x83
    x92 = mx5*x87 - x90
    x93 = -dq5*x90 + m5*x91 + (1/2)*x22*x40*x76*x81 - x87*x92
    x94 = -mx4*x77 - x18*x89 + x22*x93 - x78*x9
    x95 = dq5*x79
    x96 = -x41*x85 - x82
    x97 = x18*x79
    x98 = x22*x79
    x99 = x41*(m5*x96 + x42*x95 + x44*x95 - x88*x98 + x92*x97)
    x100 = x18*x41
    x101 = x100*x93 + x84*x89
    x102 = -my4*x77 + x101 + x6*x78 - x99
    x103 = x102*x9 + x6*x94
    x104 = dq2*x54
    x105 = Ia_screw*x104
    x106 = m_leg*x104
    x107 = x55**5
    x108 = x104*x55**3
    x109 = x40*x76
    x110 = x109*x22
    x111 = x71*x79
    x112 = Jzz5*x87 + x67*x79 + x68*x79
    x113 = Jyz5*x87 + x110*x70 + x111
    x114 = Jxy5*x98
    x115 = x109*x18
    x116 = Jxz5*x87 + x114 + x115*x69
    x117 = Jxz5*dq5*x98 - Jyz5*dq5*x97 + mx5*x86 - my5*x91 + x113*x97 - x116*x98
    x118 = mx4*x85 + my4*x83 + x100*(dq5*x110*x69 - dq5*x111 + my5*x96 - mz5*x86 + x112*x98 - x113*x87) + x117*x41 + x84*(dq5*x114 - dq5*x115*x70 - mx5*x96 + mz5*x91 - x112*x97 + x116*x87)
    M[0, 0] = m1 + m2*x3 + m2*x5 + m3*x3 + m3*x5 + m5*x14 + x0 + x1 + x10*x11 + x10*x8 + x11*x7 - x14*x20 - x14*x24 + x15*x17 + x16*x3 + x17*x26 + x17*x28 + x20*x21 + x20*x25 + x21*x24 + x24*x25 + x26*x27 + x27*x28 + x7*x8
    M[0, 1] = M[1, 0] = (1/2)*L1*m5*x19*x4*x6*x9 + (1/2)*L1*m5*x23*x4*x6*x9 + mx2*x4 - mx3*x2 - my2*x2 - my3*x4 - x10*x30 - x12*x15*x34 - x16*x31 - x20*x32 - x24*x32 - x26*x33 - x28*x33 - x30*x7 - x50
    M[0, 2] = M[2, 0] = (1/2)*m5*x2*x9 + (1/2)*m5*x4*x6 - x12*x26 - x12*x28 - x13*x26 - x13*x28
    M[0, 3] = M[3, 0] = -x50
    M[0, 4] = M[4, 0] = x12*x41*x51 + x13*x41*x51 - x38*x41 - x39*x41 + x42*x47 - x43 + x44*x47 - x45
    M[1, 1] = 2*Izz_block + Jzz2 + Jzz3 + x10*x53 + x16*x52 + x20*x58 + x24*x58 + x26*x59 + x28*x59 - x40*x64 - x40*x65 + x46*x63 + x49*x63 + x53*x7 + (1/2)*x54*(Ia_screw + m_leg)*(x55**2 + 1)**2 - 2*x56 + 2*x57 - 2*x60 + 2*x61 + x72
    M[1, 2] = M[2, 1] = -x15*x34 + x26*x34 + x28*x34
    M[1, 3] = M[3, 1] = -x41*x64 - x41*x65 + x46*x73 + x49*x73 - x56 + x57 - x60 + x61 + x72
    M[1, 4] = M[4, 1] = -x41*x60 + x41*x61 - x64 - x65 + x74
    M[2, 2] = Ia3 + m3 + m4 + x15 + x26 + x28
    M[2, 3] = M[3, 2] = 0
    M[2, 4] = M[4, 2] = x37*x41 - x41*x51
    M[3, 3] = Ia4 + x72
    M[3, 4] = M[4, 3] = x74
    M[4, 4] = Ia5 + Jzz5
    h[0] = x2*(-mx2*x75 + my3*x75 - x103) + x4*(-mx3*x75 - my2*x75 - x102*x6 + x9*x94)
    h[1] = L1*x103 + dq2*(x0*x108 + x1*x108 + x105*x107 + x105*x55 + x106*x107 + x106*x55) + x118
    h[2] = -g*m3 - g*m4 + x101 + x99
    h[3] = x118
    h[4] = x117
    for j in range(5):
        s = 0.0
        for k in range(5):
            s += M[j, k] * a[k]
        model_effort = fc[j] * v[j]
        if fc[5 + j] != 0.0:
            model_effort += fc[5 + j] * math.tanh(v[j] / fc[10])
        plant_effort = fp[j] * v[j]
        if fp[5 + j] != 0.0:
            plant_effort += fp[5 + j] * math.tanh(v[j] / fp[10])
        tau[j] = (s + h[j]) + model_effort
        rhs[j] = (tau[j] - h[j]) - plant_effort
    for j in range(5):
        s = M[j, j]
        for k in range(j):
            s -= L[j, k] * L[j, k]
        d = math.sqrt(s)
        L[j, j] = d
        for r in range(j + 1, 5):
            s = M[r, j]
            for k in range(j):
                s -= L[r, k] * L[j, k]
            L[r, j] = s / d
    for r in range(5):
        s = rhs[r]
        for k in range(r):
            s -= L[r, k] * y[k]
        y[r] = s / L[r, r]
    for r in range(4, -1, -1):
        s = y[r]
        for k in range(r + 1, 5):
            s -= L[k, r] * acc[k]
        acc[r] = s / L[r, r]
