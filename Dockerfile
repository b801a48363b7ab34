# One image for every Word2Wave service; compose picks the command.
FROM python:3.11-slim
WORKDIR /app
COPY requirements-runtime.txt pyproject.toml ./
RUN pip install --no-cache-dir -r requirements-runtime.txt
COPY shared ./shared
COPY services ./services
# the deployment profiles (certificates are mounted at run time, never baked in)
COPY deploy/profiles ./deploy/profiles
RUN pip install --no-cache-dir --no-deps -e .
ENTRYPOINT ["w2w"]
