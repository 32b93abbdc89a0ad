"""The geometry, stroke and pitch sections of the configuration (Eqs 1-12).

Angles are given in degrees in the file (fields ending ``_deg``) and exposed in radians through
properties; every other quantity is SI. Every numeric field is strict, finite and bounded
(:mod:`hfwr.config.fields`); its description says why the bounds are what they are.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from hfwr.config.fields import Range, count, entries, real, real_item

__all__ = ["STRICT", "ChordTable", "Flap", "Geometry", "Pitch"]

STRICT = ConfigDict(extra="forbid", frozen=True, validate_default=True)
"""Model settings of every section: unknown fields refused, frozen, defaults validated."""

ANGLE = Range(-90.0, 90.0, unit="deg")
"""A flap or pitch angle (:data:`FLAP_TEXT`, :data:`PITCH_TEXT` say why)."""

FLAP_TEXT = "beyond +-90 deg the wing would fold through the hub plane, which Eqs 3-4 exclude"
PITCH_TEXT = "beyond +-90 deg the wing would lead with its trailing edge, which Eqs 5-12 exclude"

CHORD = Range(0.0, 1.0, unit="m")
CHORD_TEXT = (
    "0 = no wing (zero loads); assumption: 1 m is far beyond any flapping-wing rotor "
    "(the prototype's chord is 0.055 m)"
)
R_FRAC = Range(-1.0, 2.0)
MAX_TABLE_ENTRIES = 1000


class ChordTable(BaseModel):
    """Chord as a table over span: ``r_frac`` from the flap hinge, ``chord_m`` [m]."""

    model_config = STRICT
    r_frac: list[real_item(R_FRAC)] = entries(  # type: ignore[valid-type]
        ...,
        R_FRAC,
        "span fraction from the flap hinge [-], strictly increasing, covering 0..1; "
        "assumption: a table may reach one span beyond the hinge and the tip",
        min_length=2,
        max_length=MAX_TABLE_ENTRIES,
    )
    chord_m: list[real_item(CHORD)] = entries(  # type: ignore[valid-type]
        ...,
        CHORD,
        f"chord at each r_frac [m]; {CHORD_TEXT}",
        min_length=2,
        max_length=MAX_TABLE_ENTRIES,
    )

    @model_validator(mode="after")
    def _check(self) -> ChordTable:
        if len(self.r_frac) != len(self.chord_m):
            raise ValueError(
                f"r_frac has {len(self.r_frac)} entries but chord_m has {len(self.chord_m)}"
            )
        if any(b <= a for a, b in zip(self.r_frac, self.r_frac[1:], strict=False)):
            raise ValueError("r_frac must be strictly increasing")
        if self.r_frac[0] > 0.0 or self.r_frac[-1] < 1.0:
            raise ValueError("r_frac must cover 0..1 (first <= 0, last >= 1)")
        return self


class Geometry(BaseModel):
    """Rotor geometry. The paper gives none; the defaults are the group's test platform."""

    model_config = STRICT
    n_wings: int = count(
        2,
        Range(1, 12, integer=True),
        "number of wings [-]; assumption: beyond 12 wings the wakes interact, which the "
        "blade-element model (no wing interaction) does not describe",
    )
    span_m: float = real(
        0.15,
        Range(0.01, 2.0, unit="m"),
        "wing span from flap hinge to tip [m]; assumption: insect scale (1 cm) to a large "
        "MAV (2 m), the prototype's is 0.15 m",
    )
    chord_m: float = real(0.055, CHORD, f"constant chord [m]; {CHORD_TEXT}")
    chord_table: ChordTable | None = Field(None, description="chord over span; overrides chord_m")
    hinge_offset_m: float = real(
        0.03,
        Range(0.0, 1.0, unit="m"),
        "flap-hinge distance from the rotation axis [m]; assumption: at most 1 m, the scale "
        "of the largest span",
    )
    pitch_axis_frac: float = real(
        0.25,
        Range(0.0, 1.0),
        "pitch-hinge position x0, fraction of chord from leading edge [-] (leading to trailing "
        "edge); enters the rotational force C_rot = pi (0.75 - x0) (aero.rotational_circulation) "
        "and the hinge moment (hfwr.physics.aero.hinge_moment)",
    )
    n_elements: int = count(
        12,
        Range(1, 400, integer=True),
        "number of blade elements per wing [-]; numerical: 12 converge to 1e-3 "
        "(docs/model.md), 400 bounds the cost of one cycle",
    )
    wing_mass_kg: float = real(
        0.8e-3,
        Range(0.0, 1.0, unit="kg"),
        "mass of one wing, spread uniformly over its planform [kg]; only the flapping load's "
        "inertial part uses it (readings.flap_inertia); assumption, the paper gives none; "
        "1 kg bounds a 2 m wing",
    )

    @property
    def tip_radius_m(self) -> float:
        """Rotor disc radius with the wing flat [m]."""
        return self.hinge_offset_m + self.span_m


class Flap(BaseModel):
    """Flapping stroke (Eqs 3-4). ``stroke`` names where centre and amplitude come from."""

    model_config = STRICT
    stroke: Literal["printed", "mechanical", "custom"] = Field(
        "printed",
        description=(
            "printed: beta_INIT=27.5, beta_AMP=17.5 deg as printed below Eq 4; "
            "mechanical: the stated stop range -10..35 deg (centre 12.5, amplitude 22.5); "
            "custom: beta_init_deg/beta_amp_deg (or beta_min_deg/beta_max_deg) below"
        ),
    )
    beta_init_deg: float | None = real(None, ANGLE, f"stroke centre [deg]; {FLAP_TEXT}")
    beta_amp_deg: float | None = real(
        None,
        Range(0.0, 90.0, unit="deg"),
        f"stroke half-amplitude [deg]; centre +- amplitude stays within +-90 deg: {FLAP_TEXT}",
    )
    beta_min_deg: float | None = real(None, ANGLE, f"stroke bottom [deg]; {FLAP_TEXT}")
    beta_max_deg: float | None = real(None, ANGLE, f"stroke top [deg]; {FLAP_TEXT}")
    rest_deg: float | None = real(
        None,
        ANGLE,
        f"flap angle of a static wing (f = 0) [deg], default beta_INIT - beta_AMP; {FLAP_TEXT}",
    )

    @model_validator(mode="after")
    def _check(self) -> Flap:
        explicit = [self.beta_init_deg, self.beta_amp_deg, self.beta_min_deg, self.beta_max_deg]
        if self.stroke != "custom" and any(v is not None for v in explicit):
            raise ValueError(
                f"flap.stroke = {self.stroke!r} fixes the stroke; set stroke = 'custom' to give "
                "beta_init_deg/beta_amp_deg or beta_min_deg/beta_max_deg"
            )
        if self.stroke == "custom":
            by_centre = self.beta_init_deg is not None and self.beta_amp_deg is not None
            by_range = self.beta_min_deg is not None and self.beta_max_deg is not None
            if by_centre == by_range:
                raise ValueError(
                    "flap.stroke = 'custom' needs exactly one of (beta_init_deg, beta_amp_deg) "
                    "or (beta_min_deg, beta_max_deg)"
                )
            if by_range and self.beta_min_deg > self.beta_max_deg:  # type: ignore[operator]
                raise ValueError(
                    f"flap.beta_min_deg = {self.beta_min_deg} must be <= "
                    f"flap.beta_max_deg = {self.beta_max_deg}"
                )
            centre, amp = self.centre_amplitude_deg
            if abs(centre) + amp > ANGLE.hi:
                raise ValueError(
                    f"flap.beta_init_deg +- flap.beta_amp_deg = {centre:g} +- {amp:g} must stay "
                    f"within {ANGLE.text()} (beyond it the wing passes the hub plane upside down)"
                )
        return self

    @property
    def centre_amplitude_deg(self) -> tuple[float, float]:
        """(beta_INIT, beta_AMP) [deg]."""
        if self.stroke == "printed":
            return 27.5, 17.5
        if self.stroke == "mechanical":
            return 12.5, 22.5
        if self.beta_init_deg is not None and self.beta_amp_deg is not None:
            return self.beta_init_deg, self.beta_amp_deg
        assert self.beta_min_deg is not None and self.beta_max_deg is not None
        return (
            0.5 * (self.beta_min_deg + self.beta_max_deg),
            0.5 * (self.beta_max_deg - self.beta_min_deg),
        )

    @property
    def beta_init(self) -> float:
        """Stroke centre beta_INIT [rad]."""
        return math.radians(self.centre_amplitude_deg[0])

    @property
    def beta_amp(self) -> float:
        """Stroke half-amplitude beta_AMP [rad]."""
        return math.radians(self.centre_amplitude_deg[1])

    @property
    def beta_rest(self) -> float:
        """Flap angle of a static wing [rad]."""
        if self.rest_deg is not None:
            return math.radians(self.rest_deg)
        return self.beta_init - self.beta_amp


class Pitch(BaseModel):
    """Passive pitch (Eqs 5-12): stops and the stepping fraction k."""

    model_config = STRICT
    phi_min_deg: float = real(10.0, ANGLE, f"downstroke pitch stop [deg]; {PITCH_TEXT}")
    phi_max_deg: float = real(25.0, ANGLE, f"upstroke pitch stop [deg]; {PITCH_TEXT}")
    k: float = real(
        0.9, Range(0.0, 1.0), "fraction of each stroke spent on a stop [-] (Eq 12); a fraction"
    )
    rest_stop: Literal["min", "max"] = Field(
        "min", description="stop a static wing rests on (lift aft of the pitch axis: 'min')"
    )

    @model_validator(mode="after")
    def _check(self) -> Pitch:
        if self.phi_min_deg > self.phi_max_deg:
            raise ValueError(
                f"pitch.phi_min_deg = {self.phi_min_deg} must be <= "
                f"pitch.phi_max_deg = {self.phi_max_deg}"
            )
        return self

    @property
    def phi_min(self) -> float:
        """[rad]"""
        return math.radians(self.phi_min_deg)

    @property
    def phi_max(self) -> float:
        """[rad]"""
        return math.radians(self.phi_max_deg)

    @property
    def phi_rest(self) -> float:
        """[rad]"""
        return self.phi_min if self.rest_stop == "min" else self.phi_max
