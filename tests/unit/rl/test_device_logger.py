"""DeviceEpisodeLogger keeps the same last-100 episode returns and lengths as rsl-rl's own Logger, without syncs."""

import git
import torch
from rsl_rl.utils.logger import Logger

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.rl.device_logger import DeviceEpisodeLogger


def _loggers(tmp_path, num_envs):
    cfg = {"algorithm": {}, "logger": "tensorboard"}
    out = []
    for name in ("rsl", "device"):
        logger = Logger(str(tmp_path / name), cfg, {}, num_envs, False, 1, 0, "cpu")
        logger.init_logging_writer()
        out.append(logger)
    return out[0], DeviceEpisodeLogger.from_logger(out[1])


def test_hand_computed_returns_and_lengths(tmp_path):
    _, logger = _loggers(tmp_path, 3)
    # env 0 ends after 2 steps (1 + 2 = 3), env 2 after 3 steps (0.5 * 3 = 1.5), env 1 never ends
    steps = [([1.0, 10.0, 0.5], [0, 0, 0]), ([2.0, 10.0, 0.5], [1, 0, 0]), ([7.0, 10.0, 0.5], [0, 0, 1])]
    for rew, done in steps:
        logger.process_env_step(torch.tensor(rew), torch.tensor(done), {})
    logger.sync_buffers()
    assert sorted(logger.rewbuffer) == [1.5, 3.0] and sorted(logger.lenbuffer) == [2.0, 3.0]
    # env 0's new episode has run one step with reward 7, env 1 three steps of 10
    assert logger.cur_reward_sum.tolist() == [7.0, 30.0, 0.0]


def test_matches_rsl_rl_logger_including_more_than_100_ends_at_once(tmp_path):
    torch.manual_seed(0)
    reference, logger = _loggers(tmp_path, 256)
    for step in range(40):
        rewards = torch.randn(256)
        dones = (torch.rand(256) < 0.1).long() if step != 20 else torch.ones(256, dtype=torch.long)
        extras = {"episode": {"x": torch.tensor(float(step))}} if step % 10 == 0 else {}
        reference.process_env_step(rewards, dones, extras)
        logger.process_env_step(rewards, dones, extras)
        if step in (20, 39):  # right after 256 episodes ended in one step, and at the end
            logger.sync_buffers()
            assert len(logger.rewbuffer) == len(reference.rewbuffer) == 100
            assert torch.allclose(torch.tensor(sorted(logger.rewbuffer)), torch.tensor(sorted(reference.rewbuffer)))
            assert sorted(logger.lenbuffer) == sorted(reference.lenbuffer)
    assert len(logger.ep_extras) == len(reference.ep_extras) == 4


def test_with_rnd_the_episode_bookkeeping_is_rsl_rl_own(tmp_path):
    """RND keeps extrinsic and intrinsic reward buffers the device rings do not have: rsl-rl's code fills them."""
    cfg = {"algorithm": {"rnd_cfg": {"weight": 1.0}}, "logger": "tensorboard"}
    loggers = []
    for name in ("rsl", "device"):
        logger = Logger(str(tmp_path / name), cfg, {}, 2, False, 1, 0, "cpu")
        logger.init_logging_writer()
        loggers.append(logger)
    reference, logger = loggers[0], DeviceEpisodeLogger.from_logger(loggers[1])
    for done in ([0, 0], [1, 0], [0, 1]):
        for each in (reference, logger):
            each.process_env_step(torch.tensor([1.0, 2.0]), torch.tensor(done), {}, torch.tensor([0.5, 0.25]))
    assert list(logger.rewbuffer) == list(reference.rewbuffer) == [3.0, 6.75]  # 2 x (1 + 0.5), 3 x (2 + 0.25)
    assert list(logger.irewbuffer) == list(reference.irewbuffer) == [1.0, 0.75]


def test_stores_the_git_state_of_checkouts_only(tmp_path):
    _, logger = _loggers(tmp_path, 1)
    # rsl-rl lists its own install, which a pip install is not a checkout of: no "Could not find git" warning
    assert logger.git_status_repos == []
    logger.add_git_repo(str(tmp_path))  # not in a checkout: skipped
    logger.add_git_repo(GRASP_GYM_ROOT_DIR)
    assert logger.git_status_repos == [GRASP_GYM_ROOT_DIR]


def test_a_package_installed_in_a_venv_inside_a_checkout_is_not_stored(tmp_path):
    """A venv made in the checkout (.venv/, as the README says) holds rsl-rl's install: inside the working tree,
    not tracked by it, so not one more repository to store (issue 51)."""
    checkout = tmp_path / "checkout"
    repo = git.Repo.init(checkout)
    (checkout / "code.py").write_text("x = 1\n")
    repo.index.add(["code.py"])
    repo.index.commit("code", author=git.Actor("t", "t@t"), committer=git.Actor("t", "t@t"))
    installed = checkout / ".venv" / "lib" / "site-packages" / "rsl_rl" / "__init__.py"
    installed.parent.mkdir(parents=True)
    installed.write_text("")
    _, logger = _loggers(tmp_path, 1)
    logger.git_status_repos = []
    logger.add_git_repo(str(installed))  # untracked (and not even ignored): skipped
    logger.add_git_repo(str(checkout / "code.py"))
    logger.add_git_repo(str(checkout))
    assert logger.git_status_repos == [str(checkout / "code.py"), str(checkout)]
