"""Tests of models.fields: Eq. 3-1.5 and the fields satisfying Assumption 3-1.1."""

import numpy as np
import pytest

from models.fields import GaussianField, QuadraticField, RotatedQuadraticField, SignalField

FIELDS = [
    QuadraticField(),
    QuadraticField(f_star=2.0, q_x=0.5, q_y=3.0, source=(1.0, -2.0)),
    RotatedQuadraticField(q_major=5.0, q_minor=0.5, angle=0.7, source=(-1.0, 0.5)),
    GaussianField(sigma=1.5, source=(0.5, 0.5)),
    GaussianField(f_star=3.0, sigma=0.8, tail=0.0),
]


def test_quadratic_is_eq_3_1_5():
    f = QuadraticField(f_star=2.0, q_x=0.5, q_y=3.0, source=(1.0, -2.0))
    assert f.value(3.0, 0.0) == pytest.approx(2.0 - 0.5 * 4.0 - 3.0 * 4.0, rel=1e-15)
    assert QuadraticField().value(3.0, 3.0) == -17.0  # thesis set-up: start at (3, 3)


@pytest.mark.parametrize("field", FIELDS)
def test_gradient_matches_central_differences(field):
    """Analytic gradient vs central differences (step 1e-6): relative error < 1e-7."""
    rng = np.random.default_rng(0)
    x, y = rng.uniform(-4, 4, (2, 100))
    eps = 1e-6
    fd = np.stack(
        [
            (field.value(x + eps, y) - field.value(x - eps, y)) / (2 * eps),
            (field.value(x, y + eps) - field.value(x, y - eps)) / (2 * eps),
        ],
        axis=-1,
    )
    g = field.gradient(x, y)
    assert g.shape == (100, 2)
    np.testing.assert_allclose(g, fd, rtol=1e-7, atol=1e-7 * np.abs(g).max())


@pytest.mark.parametrize("field", FIELDS)
def test_assumption_3_1_1(field):
    """Strict maximum at the source, no other critical point (gradient points inward),
    and J -> -inf far away (compact superlevel sets) unless the Gaussian tail is 0."""
    assert isinstance(field, SignalField)
    xs, ys = field.source
    x, y = np.meshgrid(np.linspace(-6, 6, 121) + xs + 1e-3, np.linspace(-6, 6, 121) + ys)
    assert np.all(field.value(x, y) < field.value(xs, ys))
    inward = np.einsum("...i,...i->...", field.gradient(x, y), np.stack([x - xs, y - ys], -1))
    assert np.all(inward < 0)
    np.testing.assert_array_equal(field.gradient(xs, ys), [0.0, 0.0])
    far = field.value(xs + 1e4, ys)
    if getattr(field, "tail", 1.0) > 0:
        assert far < -1e3
    else:
        assert far == 0.0  # the pure Gaussian: {J >= 0} is the whole plane


@pytest.mark.parametrize("field", FIELDS)
def test_broadcasting(field):
    x, y = np.zeros((4, 1)), np.zeros((1, 5))
    assert field.value(x, y).shape == (4, 5)
    assert field.gradient(x, y).shape == (4, 5, 2)
    assert np.ndim(field.value(1.0, 2.0)) == 0
    assert field.gradient(1.0, 2.0).shape == (2,)


def test_rotated_field_reduces_to_quadratic_and_rotates():
    x, y = np.random.default_rng(3).normal(size=(2, 20))
    np.testing.assert_allclose(
        RotatedQuadraticField(q_major=3.0, q_minor=0.5, angle=0.0).value(x, y),
        QuadraticField(q_x=3.0, q_y=0.5).value(x, y),
        rtol=1e-14,
    )
    rotated = RotatedQuadraticField(q_major=3.0, q_minor=0.5, angle=np.pi / 2)
    np.testing.assert_allclose(
        rotated.value(x, y), QuadraticField(q_x=0.5, q_y=3.0).value(x, y), rtol=1e-13
    )


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: QuadraticField(q_x=0.0), r"`q_x` must be > 0, got 0.0"),
        (lambda: QuadraticField(q_y=-1.0), r"`q_y` must be > 0, got -1.0"),
        (lambda: QuadraticField(source=(1.0,)), r"`source` must be a pair"),
        (lambda: QuadraticField(f_star=float("nan")), r"`f_star` must be finite"),
        (lambda: RotatedQuadraticField(q_minor=0.0), r"`q_minor` must be > 0"),
        (lambda: GaussianField(sigma=0.0), r"`sigma` must be > 0"),
        (lambda: GaussianField(tail=-0.1), r"`tail` must be >= 0"),
        (lambda: GaussianField(f_star=-1.0), r"`f_star` must be > 0"),
    ],
)
def test_bad_parameters(make, message):
    with pytest.raises(ValueError, match=message):
        make()


def test_fields_are_immutable():
    with pytest.raises(AttributeError):
        QuadraticField().q_x = 2.0
