# logger=wandb: a Weights & Biases run, offline in <run>/wandb/ unless logger.wandb_mode=online; needs pip install 'cone_mj[wandb]'.
wandb: true
