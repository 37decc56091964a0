# logger=tensorboard: event files in <run>/tensorboard/ (tensorboard --logdir runs); needs pip install 'cone_mj[tensorboard]'.
tensorboard: true
