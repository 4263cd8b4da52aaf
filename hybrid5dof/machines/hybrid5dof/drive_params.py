"""The hybrid machine's five drives (:class:`DriveParams`, held by ``Params.drives``): every number an assumption.

The report gives no drive data, so these are **catalogue-like values** for servo motors of the
size this machine needs (a 121.5 kg turntable carriage on two long ball screws, a ~40 kg ram, two
wrist axes carrying ~17 kg): typical of 0.4–2 kW AC/DC servo catalogues (rated speed 3000 rpm,
peak torque ≈ 3× rated, a 320 V DC bus, i.e. 230 V AC rectified) with rolled ball screws and
precision gearboxes. They are plausible, not measured; change them with
``Params().replace(drives=DriveParams(...))``.

* **X1, X2** (screws S1, S2): 2.0 kW servo, 6.4 N·m rated; Kt = Ke = 0.64; R = 0.8 Ω, L = 6.4 mH;
  J_m = 5.0e-4; I_cont / I_max = 10 / 30 A; Ø25 mm × 25 mm-lead screw, 2.7 m (J_t = 8.1e-4);
  η = 0.90; b = 1e-3, T_c = 0.15; 5 kN axial.
* **φ3** (ram screw, vertical): 1.0 kW brake servo, 3.2 N·m rated; Kt = Ke = 0.58; R = 1.6 Ω,
  L = 9 mH; J_m = 2.6e-4; 5.5 / 16.5 A; Ø25 mm × 20 mm-lead screw, 1.4 m (J_t = 4.2e-4); η = 0.90;
  b = 6e-4, T_c = 0.10; 4 kN axial.
* **φ4, φ5** (gearboxes): 0.4 kW servo, 1.27 N·m rated; Kt = Ke = 0.43; R = 2.3 Ω, L = 8 mH;
  J_m = 3.7e-5; 3 / 9 A; 50:1 gearbox (J_t = 1.0e-5 at the input); η = 0.85; b = 5e-5,
  T_c = 0.02; 120 N·m output.

Units: Kt [N·m/A], Ke [V·s/rad], J [kg·m²] at the motor shaft, b [N·m·s/rad], T_c [N·m]. Screw
inertias are solid steel cylinders, ``π ρ ℓ d⁴ / 32`` with ρ = 7850 kg/m³. Every motor: voltage
limit 320 V, maximum speed 4500 rpm (471 rad/s). Efficiencies are typical of ground/rolled ball
screws (0.9) and planetary gearboxes (0.85). The screw-force limits keep the nuts well below a
25 mm screw's dynamic load rating (≈ 10–15 kN).

``acceleration_limits`` are joint acceleration ratings for retiming (≈ 1 g for the linear axes,
typical of conventional machine-tool axes; rad/s² for the rotations).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

from ...drives.drive import Drive, DriveBank
from ...errors import InvalidParameters

__all__ = ["ACTUATOR_NAMES", "REFERENCE_DRIVES", "DriveParams", "ram_drive", "screw_drive", "wrist_drive"]

#: The motor coordinates, in order: the nuts on S1, S2, then the serial joints φ3, φ4, φ5.
ACTUATOR_NAMES = ("X1", "X2", "phi3", "phi4", "phi5")

_STEEL = 7850.0  # kg/m³
_VOLTAGE = 320.0  # V: a 230 V AC supply rectified
_MAX_SPEED = 4500.0 * 2.0 * math.pi / 60.0  # rad/s


def _screw_inertia(diameter: float, length: float) -> float:
    """Inertia of a solid steel screw [kg·m²] of ``diameter`` and ``length`` [m]."""
    return math.pi * _STEEL * length * diameter**4 / 32.0


def screw_drive(name: str) -> Drive:
    """The 2.0 kW servo on a Ø25 × 25 mm, 2.7 m ball screw (S1, S2)."""
    return Drive(name=name, resistance=0.8, inductance=6.4e-3, torque_constant=0.64, emf_constant=0.64,
                 rotor_inertia=5.0e-4, transmission_inertia=_screw_inertia(0.025, 2.7), lead=0.025, gear=1.0,
                 efficiency=0.90, viscous_friction=1.0e-3, coulomb_friction=0.15, voltage_limit=_VOLTAGE,
                 current_limit=30.0, continuous_current=10.0, max_speed=_MAX_SPEED, effort_limit=5000.0)


def ram_drive() -> Drive:
    """The 1.0 kW brake servo on the Ø25 × 20 mm, 1.4 m vertical ram screw (φ3)."""
    return Drive(name="phi3", resistance=1.6, inductance=9.0e-3, torque_constant=0.58, emf_constant=0.58,
                 rotor_inertia=2.6e-4, transmission_inertia=_screw_inertia(0.025, 1.4), lead=0.020, gear=1.0,
                 efficiency=0.90, viscous_friction=6.0e-4, coulomb_friction=0.10, voltage_limit=_VOLTAGE,
                 current_limit=16.5, continuous_current=5.5, max_speed=_MAX_SPEED, effort_limit=4000.0)


def wrist_drive(name: str) -> Drive:
    """The 0.4 kW servo on a 50:1 gearbox (φ4, φ5)."""
    return Drive(name=name, resistance=2.3, inductance=8.0e-3, torque_constant=0.43, emf_constant=0.43,
                 rotor_inertia=3.7e-5, transmission_inertia=1.0e-5, lead=0.0, gear=50.0, efficiency=0.85,
                 viscous_friction=5.0e-5, coulomb_friction=0.02, voltage_limit=_VOLTAGE, current_limit=9.0,
                 continuous_current=3.0, max_speed=_MAX_SPEED, effort_limit=120.0)


_X1, _X2, _RAM = screw_drive("X1"), screw_drive("X2"), ram_drive()
_PHI4, _PHI5 = wrist_drive("phi4"), wrist_drive("phi5")


@dataclass(frozen=True)
class DriveParams:
    """The five drives of the hybrid machine and the joint acceleration ratings (assumptions, see module).

    Attributes:
        x1, x2: the drives of the nuts on screws S1 and S2 (the same reflected inertia: the
            closed-loop model puts one rotor inertia on both screws).
        ram: the drive of φ3. phi4, phi5: the wrist drives.
        acceleration_limits: joint acceleration ratings for retiming (φ1 [m/s²], φ2 [rad/s²],
            φ3 [m/s²], φ4, φ5 [rad/s²]), 5 positive values.
    """

    x1: Drive = _X1
    x2: Drive = _X2
    ram: Drive = _RAM
    phi4: Drive = _PHI4
    phi5: Drive = _PHI5
    acceleration_limits: tuple[float, ...] = (10.0, 20.0, 10.0, 40.0, 40.0)

    def __post_init__(self) -> None:
        for item in fields(self):
            if item.name != "acceleration_limits" and not isinstance(getattr(self, item.name), Drive):
                raise InvalidParameters(f"DriveParams.{item.name} must be a hybrid5dof.drives.Drive, "
                                        f"got {type(getattr(self, item.name)).__name__}")
        names = tuple(d.name for d in self.drives)
        if names != ACTUATOR_NAMES:
            raise InvalidParameters(f"the drives must be named {list(ACTUATOR_NAMES)} in order, got {list(names)}")
        if not (self.x1.is_screw and self.x2.is_screw and self.ram.is_screw):
            raise InvalidParameters("the drives X1, X2 and phi3 turn ball screws: they need a lead > 0 m")
        if self.phi4.is_screw or self.phi5.is_screw:
            raise InvalidParameters("the drives phi4 and phi5 are rotary (gearboxes): their lead must be 0")
        a, b = self.x1.reflected_inertia, self.x2.reflected_inertia
        if not math.isclose(a, b, rel_tol=1e-9):
            raise InvalidParameters(
                f"the screw drives X1 and X2 must reflect the same inertia to their nuts (the closed-loop model "
                f"carries one rotor inertia for both screws), got {a:.6g} and {b:.6g} kg"
            )
        try:
            limits = tuple(float(x) for x in self.acceleration_limits)
        except (TypeError, ValueError) as exc:
            raise InvalidParameters(f"acceleration_limits must be 5 numbers, got {self.acceleration_limits!r}") from exc
        if len(limits) != 5 or not all(math.isfinite(x) and x > 0.0 for x in limits):
            raise InvalidParameters(
                f"acceleration_limits must be 5 finite values > 0, got {self.acceleration_limits!r}"
            )
        object.__setattr__(self, "acceleration_limits", limits)

    @property
    def drives(self) -> tuple[Drive, ...]:
        """The five drives in :data:`ACTUATOR_NAMES` order."""
        return (self.x1, self.x2, self.ram, self.phi4, self.phi5)

    def bank(self) -> DriveBank:
        """The drives stacked into arrays (5,) for vectorised use."""
        return DriveBank.of(self.drives)

    @property
    def rotor_inertia(self) -> tuple[float, ...]:
        """The reflected inertias as ``Params.rotor_inertia`` entries (5,) for the closed-loop machine.

        Entry 0 goes on both screws X1 and X2, entry 1 (φ2) is unused there; entries 2..4 are φ3..φ5
        [kg, –, kg, kg·m², kg·m²].
        """
        r = [d.reflected_inertia for d in self.drives]
        return (r[0], 0.0, r[2], r[3], r[4])

    def replace(self, **changes: Any) -> DriveParams:
        """A copy with ``changes`` (drive fields by name, ``acceleration_limits``), validated."""
        unknown = sorted(set(changes) - {f.name for f in fields(self)})
        if unknown:
            raise InvalidParameters(f"unknown DriveParams field(s) {unknown}; valid: {[f.name for f in fields(self)]}")
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values.update(changes)
        return DriveParams(**values)

    def describe(self) -> dict[str, Any]:
        """Every drive's numbers (SI) and derived figures, JSON-able."""
        out: dict[str, Any] = {}
        for d in self.drives:
            entry = {f.name: getattr(d, f.name) for f in fields(d)}
            entry.update(ratio=float(d.ratio), reflected_inertia=float(d.reflected_inertia),
                         peak_torque=float(d.peak_torque), continuous_torque=float(d.continuous_torque),
                         electrical_time_constant=float(d.electrical_time_constant))
            out[d.name] = entry
        out["acceleration_limits"] = list(self.acceleration_limits)
        return out


#: The reference drives (the table above).
REFERENCE_DRIVES = DriveParams()
