# logger=mlflow: a run in a local store runs/mlflow/ (sqlite) or logger.tracking_uri=; a sweep is one experiment.
# Needs pip install 'cone_mj[mlflow]' (mlflow-skinny; full mlflow for its UI: mlflow ui --backend-store-uri ...).
mlflow: true
