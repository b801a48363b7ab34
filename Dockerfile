# One image for every Word2Wave service; compose picks the command.
FROM python:3.11-slim
WORKDIR /app
COPY requirements.txt pyproject.toml ./
RUN pip install --no-cache-dir --extra-index-url https://download.pytorch.org/whl/cpu -r requirements.txt
COPY shared ./shared
COPY services ./services
RUN pip install --no-cache-dir --no-deps -e .
ENTRYPOINT ["w2w"]
