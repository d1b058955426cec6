"""Run only by the harness self-check (expect_failure.py): this test must fail."""


def test_deliberate_failure():
    assert 1 + 1 == 3, "DELIBERATE-FAILURE-MARKER: a failing test must make the lane exit non-zero"
