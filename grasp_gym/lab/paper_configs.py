"""The paper's four configurations of the 2×2: their display names and the grasp success the paper reports."""

# The paper's reported grasp success (its success figure and text), for the comparison table.
PAPER_SUCCESS = {
    "franka_grasp_snn": "≈ 80 %",
    "franka_grasp_ann": "≈ 50 %",
    "franka_grasp_snn_vanilla": "≈ 45 %",
    "franka_grasp_ann_vanilla": "15–19 %",
}
LABELS = {
    "franka_grasp_snn": "SNN + CRL",
    "franka_grasp_ann": "ANN + CRL",
    "franka_grasp_snn_vanilla": "SNN vanilla",
    "franka_grasp_ann_vanilla": "ANN vanilla",
}
