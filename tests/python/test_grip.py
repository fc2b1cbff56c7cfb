"""activesense.grip: policy decisions from Python identical to the C++ ones; the sample file."""
import pytest

from conftest import reference_records
from activesense import grip, InvalidArgument, ParseError


def learner_from(records):
    learner = grip.MonteCarloLearner()
    for fields in records["episode"]:
        learner.add_episode([grip.GripStep(int(fields[0]), float(fields[1]), float(fields[2]), float(fields[3]))])
    return learner


def test_policy_decisions_are_the_cpp_decisions_bit_for_bit():
    records = reference_records("grip")
    assert len(records["episode"]) == 288
    policy = learner_from(records).policy()
    for fields in records["grip"]:
        d = policy.decide(grip.GripState(int(fields[1]), float(fields[2])))
        assert int(d.status) == int(fields[3])
        if d.ok():
            assert [d.action_rad, d.value] == [float(fields[4]), float(fields[5])], fields
    assert policy.decide(grip.GripState(2, 0.0)).status == grip.DecisionStatus.no_samples


def test_the_sample_file_round_trip_gives_the_same_policy(tmp_path):
    records = reference_records("grip")
    learner = learner_from(records)
    path = str(tmp_path / "samples.txt")
    grip.save_learner(learner, path)
    loaded = grip.load_learner(path)
    assert len(loaded.episodes()) == len(learner.episodes())
    for pose in (0.0, 1.3, 4.4):
        a = learner.policy().decide(grip.GripState(0, pose))
        b = loaded.policy().decide(grip.GripState(0, pose))
        assert (a.action_rad, a.value) == (b.action_rad, b.value)


def test_bad_episodes_and_files_raise(tmp_path):
    learner = grip.MonteCarloLearner()
    with pytest.raises(InvalidArgument, match="episode"):
        learner.add_episode([])
    with pytest.raises(InvalidArgument, match="rating"):
        learner.add_episode([grip.GripStep(0, 0.0, 0.0, 11.0)])
    with pytest.raises(InvalidArgument, match="discount"):
        grip.MonteCarloLearner(grip.LearnerParameters(discount=2.0))
    bad = tmp_path / "bad.txt"
    bad.write_text("activesense-grip-samples 1\ndiscount x\n")
    with pytest.raises(ParseError) as raised:
        grip.load_learner(str(bad))
    assert raised.value.file == str(bad) and raised.value.line == 2
