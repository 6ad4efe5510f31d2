"""grasp_gym: massively parallel robot learning with a fully spiking actor-critic on MuJoCo Warp."""
from setuptools import find_packages, setup

setup(
    name="grasp_gym",
    version="0.1.0",
    description="legged_gym-style Franka grasping with a fully spiking actor-critic on MuJoCo Warp and rsl-rl",
    packages=find_packages(exclude=("tests", "scripts")),
    python_requires=">=3.10",
    install_requires=[
        "torch>=2.4",
        "rsl-rl-lib>=5.5.1,<6",
        "tensordict",
        "mujoco>=3.3,<5",
        "mujoco-warp>=3.3,<5",
        "warp-lang>=1.9,<2",
        "numpy",
        "tensorboard",
        "pyyaml",
        "tqdm",
    ],
    extras_require={
        "test": ["pytest", "onnx", "onnxscript", "onnxruntime", "imageio", "imageio-ffmpeg", "nir", "matplotlib"],
        "video": ["imageio", "imageio-ffmpeg"],
        "nir": ["nir"],
        "plot": ["matplotlib"],
    },
)
