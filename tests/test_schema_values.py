"""The shared value helpers of ``hydrajax.schema``: JSON-safe numbers and choices."""

import math

import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax import schema


@pytest.mark.parametrize(
    ("value", "want"),
    [
        (math.inf, None),  # a settling time that never happens
        (-math.inf, None),
        (math.nan, None),
        (np.float64(2.5), 2.5),
        (jnp.asarray(1.25), 1.25),  # a 0-d JAX result
        (np.int64(3), 3),
        (True, True),
        (np.bool_(False), False),
        ("never", "never"),
        (None, None),
    ],
)
def test_finite_or_none_gives_plain_json_values(value, want):
    got = schema.finite_or_none(value)
    assert got == want and type(got) is type(want)  # plain Python types: json.dumps takes them


def test_choice_names_the_key_and_the_choices():
    assert schema.choice("sine", "reference", ("square", "sine")) == "sine"
    with pytest.raises(schema.SchemaError, match="reference.*expected one of square, sine"):
        schema.choice("ramp", "reference", ("square", "sine"))
    with pytest.raises(schema.SchemaError):
        schema.choice(3, "reference", ("square", "sine"))  # not a string at all
