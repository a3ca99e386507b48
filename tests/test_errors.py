"""The shared count check of the configs: the first field below its minimum, named."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from acromonk_bt.errors import UsageError, require_at_least


@dataclass(frozen=True)
class _Counts:
    episodes: int = 1
    steps: int = 0


def test_the_first_count_below_its_minimum_is_named_with_a_hint():
    require_at_least("rl train", _Counts(), ("episodes",))
    require_at_least("rl train", _Counts(), ("steps",), minimum=0)
    with pytest.raises(UsageError) as error:
        require_at_least("rl train", _Counts(episodes=0, steps=-1), ("episodes", "steps"))
    assert str(error.value) == "rl train: episodes = 0 (hint: use >= 1)"
